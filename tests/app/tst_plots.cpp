// The plots, the cart-pole view and the lessons' notation, on their own (offscreen): legends
// outside the data, phase boundaries on steps per trial, the longest trial fully drawn, log ticks
// that start at 1, time axes that start afresh on reset, no force arrow for a force shown as 0 N,
// and every shipped lesson's equations rendered as math.
#include "CartPoleView.h"
#include "LessonPanel.h"
#include "PlotStyle.h"
#include "TrainingPlots.h"

#include "hbac/Config.hpp"

#include <qcustomplot.h>

#include <QtTest>

#include <QDir>
#include <QSettings>
#include <QFileInfo>
#include <QTemporaryDir>
#include <QImage>
#include <QRegularExpression>

#include <random>

namespace {
int arrowPixels(const QImage& image)
{
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const QColor c = image.pixelColor(x, y);
            n += std::abs(c.red() - 170) < 8 && std::abs(c.green() - 60) < 8 && std::abs(c.blue() - 160) < 8;
        }
    return n;
}
} // namespace

class TestPlots : public QObject {
    Q_OBJECT
private slots:
    // A plot's own export starts in the folder of the last export (and a folder that is gone is
    // not suggested).
    void exportsRememberTheirFolder()
    {
        QCoreApplication::setOrganizationName("hbac-workbench-plot-tests");
        QSettings().remove("export/folder");
        QCOMPARE(TrainingPlots::suggestedExportPath("steps.png"), QString("steps.png"));
        QTemporaryDir dir;
        TrainingPlots::rememberExportFolder(dir.filePath("a.svg"));
        QCOMPARE(TrainingPlots::suggestedExportPath("steps.png"), QDir(dir.path()).filePath("steps.png"));
        const QString gone = dir.path();
        dir.remove();
        QCOMPARE(TrainingPlots::suggestedExportPath("steps.png"), QString("steps.png"));
        QSettings().remove("export/folder");
        QVERIFY(!gone.isEmpty());
    }

    void initTestCase() { QLocale::setDefault(QLocale::c()); }

    // A two-level run's plots, filled with random trials and traces at random sizes: no legend
    // overlaps its plot's data area.
    void legendsNeverCoverTheData()
    {
        std::mt19937 rng(7);
        for (int round = 0; round < 6; ++round) {
            TrainingPlots plots;
            plots.resize(400 + static_cast<int>(rng() % 900), 300 + static_cast<int>(rng() % 500));
            plots.show();
            QVERIFY(QTest::qWaitForWindowExposed(&plots));
            plots.reset(1 + round % 2);
            QVector<double> trial, steps;
            QVector<QVector<double>> deltas(1 + round % 2);
            for (int i = 0; i < 300; ++i) {
                trial << i + 1;
                steps << 1 + static_cast<double>(rng() % 20000);
                for (auto& d : deltas)
                    d << static_cast<double>(rng() % 100) / 1000.0;
            }
            plots.addTrials(trial, steps, deltas);
            QVector<double> t, v;
            for (int i = 0; i < 200; ++i) {
                t << i * 0.02;
                v << std::sin(i * 0.1);
            }
            plots.setTraces(t, v, v, v, v, v);
            for (QCustomPlot* p : plots.plots()) {
                if (!p->isVisible())
                    continue;
                p->replot();
                QVERIFY(p->legend->visible());
                QVERIFY2(p->legend->itemCount() > 0, qPrintable(p->objectName()));
                const QRect data = p->axisRect()->rect();
                const QRect legend = p->legend->outerRect();
                QVERIFY2(!data.intersects(legend),
                         qPrintable(QString("%1: legend %2,%3 %4x%5 over the data %6,%7 %8x%9")
                                        .arg(p->objectName())
                                        .arg(legend.x()).arg(legend.y()).arg(legend.width()).arg(legend.height())
                                        .arg(data.x()).arg(data.y()).arg(data.width()).arg(data.height())));
                QVERIFY2(p->rect().contains(legend), qPrintable(p->objectName()));
            }
        }
    }

    // Phase boundaries: drawn where they are set, labelled, replaced by the next set, gone on
    // reset.
    void phaseBoundariesAreMarkedAndCleared()
    {
        TrainingPlots plots;
        plots.reset(1);
        QVERIFY(plots.phaseLabels().isEmpty());
        plots.setPhaseMarks({{12.5, "phase II"}});
        QCOMPARE(plots.phaseLabels(), QStringList{"phase II"});
        plots.setPhaseMarks({{12.5, "phase II"}, {40.5, "phase III"}, {41.5, "phase IV"}});
        QCOMPARE(plots.phaseLabels(), (QStringList{"phase II", "phase III", "phase IV"}));
        int lines = 0;
        for (int i = 0; i < plots.stepsPlot()->itemCount(); ++i)
            if (auto* line = qobject_cast<QCPItemStraightLine*>(plots.stepsPlot()->item(i))) {
                ++lines;
                QVERIFY(line->point1->coords().x() == line->point2->coords().x()); // vertical
            }
        QCOMPARE(lines, 3);
        // The labels above the axes, none over the data, none over another (close phases stack),
        // all inside the plot.
        plots.resize(900, 700);
        plots.show();
        QVERIFY(QTest::qWaitForWindowExposed(&plots));
        plots.stepsPlot()->xAxis->setRange(0, 50); // every boundary in view
        plots.stepsPlot()->replot();
        plots.stepsPlot()->replot(); // once more: the first sizes the band the labels asked for
        const QRect axes = plots.stepsPlot()->axisRect()->rect();
        QList<QRectF> boxes;
        for (int i = 0; i < plots.stepsPlot()->itemCount(); ++i)
            if (auto* label = qobject_cast<QCPItemText*>(plots.stepsPlot()->item(i))) {
                const QPointF at = label->position->pixelPosition();
                const double w = QFontMetricsF(label->font()).horizontalAdvance(label->text()) + 6;
                const double h = QFontMetricsF(label->font()).height();
                const bool right = label->positionAlignment() & Qt::AlignRight;
                const QRectF box(right ? at.x() - w : at.x(), at.y() - h, w, h);
                QVERIFY2(box.bottom() <= axes.top() + 1, qPrintable(QString("%1 at y %2 (ratio %4), axes from %3").arg(label->text()).arg(box.bottom()).arg(axes.top()).arg(label->position->coords().y())));
                QVERIFY2(box.top() >= 0 && box.left() >= 0 && box.right() <= plots.stepsPlot()->width(), qPrintable(QString("%1: %2,%3 %4x%5 in %6x%7").arg(label->text()).arg(box.x()).arg(box.y()).arg(box.width()).arg(box.height()).arg(plots.stepsPlot()->width()).arg(plots.stepsPlot()->height())));
                for (const QRectF& other : boxes)
                    QVERIFY2(!other.adjusted(1, 1, -1, -1).intersects(box.adjusted(1, 1, -1, -1)), qPrintable(label->text()));
                boxes << box;
            }
        QCOMPARE(boxes.size(), 3);
        plots.reset(1);
        QVERIFY(plots.phaseLabels().isEmpty());
        QCOMPARE(plots.stepsPlot()->itemCount(), 0);
    }

    // Under Response Induction the delta_i plot marks k1, the level delta_i approaches (Figure 5):
    // a horizontal line inside the axis range from the start, through a reset, gone with 0.
    void inductionLevelIsMarkedOnTheDeltaPlot()
    {
        TrainingPlots plots;
        plots.reset(1);
        auto k1Line = [&plots]() -> QCPItemStraightLine* {
            for (int i = 0; i < plots.deltaPlot()->itemCount(); ++i)
                if (auto* line = qobject_cast<QCPItemStraightLine*>(plots.deltaPlot()->item(i)))
                    if (line->visible())
                        return line;
            return nullptr;
        };
        QVERIFY(!k1Line());
        plots.setInductionLevel(0.35);
        QCOMPARE(plots.inductionLevel(), 0.35);
        for (int pass = 0; pass < 2; ++pass) { // before and after a reset
            QCPItemStraightLine* line = k1Line();
            QVERIFY(line);
            QCOMPARE(line->point1->coords().y(), 0.35);
            QCOMPARE(line->point2->coords().y(), 0.35);
            QVERIFY(plots.deltaPlot()->yAxis->range().upper > 0.35); // in view before any trial
            plots.reset(1);
        }
        QVector<double> trial{1, 2}, steps{10, 20};
        plots.addTrials(trial, steps, {{0.01, 0.9}});
        QVERIFY(plots.deltaPlot()->yAxis->range().upper >= 0.9);
        plots.setInductionLevel(0.0);
        QVERIFY(!k1Line());
        QVERIFY(std::isnan(plots.inductionLevel()));
    }

    // The longest trial (a success) is drawn whole: its marker below the top of the axes, on the
    // log and the linear axis, whatever the longest trial is.
    void theLongestTrialIsFullyVisible()
    {
        for (bool log : {true, false})
            for (double longest : {20000.0, 3000.0, 150.0, 12.0}) {
                TrainingPlots plots;
                plots.resize(600, 400);
                plots.show();
                QVERIFY(QTest::qWaitForWindowExposed(&plots));
                plots.setLogSteps(log);
                plots.reset(0);
                plots.addTrials({1, 2, 3}, {5, longest, 7}, {});
                QCustomPlot* p = plots.stepsPlot();
                p->replot();
                const double y = p->yAxis->coordToPixel(longest);
                const double marker = p->graph(0)->scatterStyle().size(); // its diameter
                QVERIFY2(y - p->axisRect()->top() >= marker,
                         qPrintable(QString("%1 steps drawn %2 px below the top (%3 axis)")
                                        .arg(longest).arg(y - p->axisRect()->top()).arg(log ? "log" : "linear")));
            }
    }

    // The log axis of steps per trial starts at 1 and counts 1 2 5 10 20 ... where there is room,
    // powers of ten on a long run, and never more labels than fit the axis's height.
    void logTicksStartAtOne()
    {
        for (const QSize size : {QSize(900, 1000), QSize(600, 400), QSize(440, 240)}) {
            TrainingPlots plots;
            plots.resize(size);
            plots.show();
            QVERIFY(QTest::qWaitForWindowExposed(&plots));
            plots.setLogSteps(true);
            plots.reset(0);
            QCustomPlot* p = plots.stepsPlot();
            QStringList seen[2];
            for (int when = 0; when < 2; ++when) {
                if (when == 1)
                    plots.addTrials({1, 2}, {3, 20000}, {});
                p->replot();
                p->replot(); // the second with the tick count for the laid-out height
                const QStringList labels = p->yAxis->tickVectorLabels();
                const QString what = QString("%1x%2 %3: %4")
                                         .arg(size.width())
                                         .arg(size.height())
                                         .arg(when ? "at 20000 steps" : "at reset", labels.join(' '));
                QVERIFY2(labels.value(0) == "1" && !labels.join(' ').contains('e'), qPrintable(what));
                const int line = QFontMetrics(p->yAxis->tickLabelFont()).height();
                QVERIFY2(labels.size() <= 2 || labels.size() * line * 3 / 2 <= p->axisRect()->height(), qPrintable(what)); // two at the least
                const QVector<double> ticks = p->yAxis->tickVector();
                for (int i = 1; i < ticks.size(); ++i)
                    QVERIFY(ticks[i] > ticks[i - 1]);
                seen[when] = labels;
            }
            if (size.height() >= 1000) {
                QVERIFY2(seen[0].contains("2") && seen[0].contains("5") && seen[0].contains("10"), qPrintable(seen[0].join(' ')));
                QVERIFY2(seen[1].contains("10000") && !seen[1].contains("2"), qPrintable(seen[1].join(' ')));
            }
        }
    }

    // A two-level run exported for print (85 mm, 8 pt): every plot is drawn with its legend and
    // the phase boundaries, text of 8 pt or more, and the plots on screen are as before.
    void twoLevelExportForPrint()
    {
        TrainingPlots plots;
        plots.resize(1000, 600);
        plots.show();
        QVERIFY(QTest::qWaitForWindowExposed(&plots));
        plots.reset(1);
        QVector<double> trial, steps;
        QVector<QVector<double>> deltas(1);
        for (int i = 0; i < 400; ++i) {
            trial << i + 1;
            steps << 10 + i * 40;
            deltas[0] << 0.01 * (i % 7);
        }
        plots.addTrials(trial, steps, deltas);
        QVector<double> t, v;
        for (int i = 0; i < 100; ++i) {
            t << i * 0.02;
            v << 0.5;
        }
        plots.setTraces(t, v, v, v, v, v);
        plots.setPhaseMarks({{120.5, "phase II"}, {300.5, "phase III"}});
        const QList<QCPLayoutElement*> before = plots.stepsPlot()->plotLayout()->elements(true);
        QTemporaryDir dir;
        QString error;
        const QStringList files = plots.exportAllForPrint(dir.path(), TrainingPlots::PrintSize{}, &error);
        QVERIFY2(files.size() == 16, qPrintable(error));
        // A journal column (85 x 60 mm): each legend inside the axes, none cut at the page's
        // edge (its last rows of pixels white), and the plots look as before afterwards.
        for (const char* name : {"steps-per-trial", "critic-and-reinforcement-recent-steps", "pole-angle-and-plan-recent-steps"}) {
            const QImage png(dir.filePath(QString(name) + ".png"));
            QVERIFY(!png.isNull());
            for (int y = png.height() - 3; y < png.height(); ++y)
                for (int x = 0; x < png.width(); ++x)
                    QVERIFY2(QColor(png.pixel(x, y)) == QColor(Qt::white), qPrintable(QString("%1 at %2,%3").arg(name).arg(x).arg(y)));
        }
        for (QCustomPlot* p : plots.plots())
            QVERIFY2(p->legend->layout() != p->axisRect()->insetLayout(), qPrintable(p->objectName()));
        auto svgOf = [&dir](const QString& name) {
            QFile f(dir.filePath(name + ".svg"));
            return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
        };
        const QString steps_ = svgOf("steps-per-trial");
        for (const char* text : {"phase II", "phase III", "mean of 50 trials", "Steps per trial"})
            QVERIFY2(steps_.contains(text), text);
        QVERIFY(svgOf("pole-angle-and-plan-recent-steps").contains("plan Y₁"));
        for (const QString& f : files)
            if (f.endsWith(".svg"))
                for (const QRegularExpressionMatch& m : QRegularExpression("font-size=\"([0-9.]+)(pt|px)?\"").globalMatch(svgOf(QFileInfo(f).completeBaseName())))
                    QVERIFY2(m.captured(1).toDouble() >= 8.0, qPrintable(f + ": " + m.captured(0)));
        // Back on screen: the legend where the screen's width puts it, the marks still there.
        plots.stepsPlot()->replot();
        QCOMPARE(plots.stepsPlot()->plotLayout()->elements(true).size(), before.size());
        QCOMPARE(plots.phaseLabels(), (QStringList{"phase II", "phase III"}));
        // The labels take the palette they are drawn in: dark on a dark theme, black for print.
        QPalette dark;
        dark.setColor(QPalette::Base, QColor(30, 30, 30));
        dark.setColor(QPalette::Text, QColor(230, 230, 230));
        stylePlot(plots.stepsPlot(), plots.font(), 1.0, dark);
        int labels = 0;
        for (int i = 0; i < plots.stepsPlot()->itemCount(); ++i)
            if (auto* label = qobject_cast<QCPItemText*>(plots.stepsPlot()->item(i))) {
                ++labels;
                QCOMPARE(label->color(), QColor(230, 230, 230));
                QCOMPARE(label->brush().color().rgb(), QColor(30, 30, 30).rgb());
            }
        QCOMPARE(labels, 2);
        QVERIFY(!plots.exportAllForPrint(dir.path(), TrainingPlots::PrintSize{}, &error).isEmpty());
        QImage print(dir.filePath("steps-per-trial.png"));
        QVERIFY(!print.isNull());
        QCOMPARE(QColor(print.pixel(2, 2)), QColor(Qt::white)); // a white page whatever the theme
    }

    // Reset forgets the recent steps' time axes (a new run starts at 0 s).
    void resetClearsTheTimeAxes()
    {
        TrainingPlots plots;
        plots.reset(1);
        QVector<double> t, v;
        for (int i = 0; i < 100; ++i) {
            t << 500.0 + i * 0.02;
            v << 0.1;
        }
        plots.setTraces(t, v, v, v, v, v);
        QVERIFY(plots.valuePlot()->xAxis->range().lower >= 500.0);
        plots.reset(1);
        for (QCustomPlot* p : {plots.valuePlot(), plots.anglePlot()}) {
            QCOMPARE(p->xAxis->range().lower, 0.0);
            QVERIFY(p->xAxis->range().upper <= 10.0);
            for (int g = 0; g < p->graphCount(); ++g)
                QCOMPARE(p->graph(g)->dataCount(), 0);
        }
    }

    // The force arrow: none for a force shown as 0.0 N, one for a force that is shown, its
    // length growing with the force.
    void forceArrowOnlyForAForceShown()
    {
        CartPoleView view;
        view.resize(720, 360);
        view.setLimits(2.4, 12.0 * M_PI / 180.0, 10.0, 1.0);
        auto drawn = [&view](double force) {
            CartPoleView::Frame f;
            f.force = force;
            view.setFrame(f);
            return arrowPixels(view.grab().toImage());
        };
        QCOMPARE(drawn(0.0), 0);
        QCOMPARE(drawn(0.02), 0);
        QCOMPARE(drawn(-0.04), 0);
        const int small = drawn(0.3), medium = drawn(3.0), full = drawn(-10.0);
        QVERIFY2(small > 0, "a 0.3 N force has an arrow");
        QVERIFY2(medium > small && full > medium, qPrintable(QString("%1 %2 %3").arg(small).arg(medium).arg(full)));
    }

    // Lesson notation as math: the forms it uses, and every shipped lesson rendered with no plain
    // notation left (no ^, no x_t, no Greek letter spelt out) and every preset key kept as written.
    void lessonEquationsAreMath()
    {
        QCOMPARE(LessonPanel::mathHtml("p_t = sum over k of gamma^k r_(t+k+1)"),
                 QString::fromUtf8("p<sub>t</sub> = Σ<sub>k</sub> γ<sup>k</sup> r<sub>t+k+1</sub>"));
        QCOMPARE(LessonPanel::mathHtml("exp(-delta_i^2/k2^2) with bac2.gamma = 0.95"),
                 QString::fromUtf8("exp(−δ<sub>i</sub><sup>2</sup>/k<sub>2</sub><sup>2</sup>) with bac2.gamma = 0.95"));
        QCOMPARE(LessonPanel::mathHtml("r_hat = r_(t+1) + gamma p_(t+1) - p_t, a < b"),
                 QString::fromUtf8("r̂ = r<sub>t+1</sub> + γ p<sub>t+1</sub> − p<sub>t</sub>, a &lt; b"));
        const QDir dir(QStringLiteral(HBAC_SOURCE_DIR "/presets/lessons"));
        const QStringList files = dir.entryList({"*.json"});
        QVERIFY(files.size() >= 4);
        QCOMPARE(LessonPanel::mathHtml("s_(t+1) = Phi s_t + Gamma y_t; T = tau / |ln |mu||, lambda"),
                 QString::fromUtf8("s<sub>t+1</sub> = Φ s<sub>t</sub> + Γ y<sub>t</sub>; T = τ / |ln |μ||, λ"));
        static const QRegularExpression plain(R"((\^|\b(gamma|delta|theta|eta|sqrt|mu|tau|lambda|Phi|Gamma)\b|[A-Za-z)]_[A-Za-z0-9(]))");
        static const QRegularExpression key(R"((?<![\w.])[A-Za-z]\w*(?:\.\w+)+)");
        for (const QString& f : files) {
            const hbac::Config c = hbac::loadPreset(dir.filePath(f).toStdString());
            QVERIFY2(!c.lesson.steps.empty(), qPrintable(f));
            for (const hbac::LessonStep& s : c.lesson.steps)
                for (const std::string& text : {s.watch, s.equation, s.next}) {
                    const QString source = QString::fromStdString(text);
                    QString html = LessonPanel::mathHtml(source);
                    // Keys as written, then nothing plain outside them.
                    for (auto it = key.globalMatch(source); it.hasNext();) {
                        const QString k = it.next().captured();
                        QVERIFY2(html.contains(k), qPrintable(f + ": " + k));
                        html.remove(k);
                    }
                    const auto m = plain.match(html);
                    QVERIFY2(!m.hasMatch(), qPrintable(f + ": '" + m.captured() + "' in " + html));
                }
        }
    }
};

QTEST_MAIN(TestPlots)
#include "tst_plots.moc"
