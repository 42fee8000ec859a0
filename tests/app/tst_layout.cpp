// The window on small and large screens: run by CTest once per screen of tests/app/screens/
// (the offscreen platform with that screen size). The first launch fits the screen, presenter
// mode never makes the window larger than the screen and gives the cart-pole view more room,
// and leaving it restores the layout as it was.
#include "CartPoleView.h"
#include "LessonPanel.h"
#include "ParameterPanel.h"
#include "MainWindow.h"
#include "TrainingPlots.h"
#include "TrainingWorker.h"

#include <qcustomplot.h>

#include <QtTest>

#include <QAction>
#include <QAbstractSpinBox>
#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <QPushButton>
#include <QTextBrowser>
#include <QDockWidget>
#include <QScreen>
#include <QSettings>
#include <QAbstractScrollArea>
#include <QScrollBar>
#include <QTabBar>
#include <QLabel>
#include <QToolBar>

namespace {
QString preset(const char* name)
{
    return QStringLiteral(HBAC_SOURCE_DIR "/presets/") + QString::fromLatin1(name);
}

QString describe(const QWidget& w)
{
    const QRect g = w.frameGeometry();
    return QString("window %1x%2 at %3,%4 on a screen of %5x%6")
        .arg(g.width())
        .arg(g.height())
        .arg(g.x())
        .arg(g.y())
        .arg(w.screen()->availableGeometry().width())
        .arg(w.screen()->availableGeometry().height());
}

int area(const QWidget* w)
{
    return w->width() * w->height();
}

// Waits until the window's layout has stopped changing: its size, its view's size and its docks
// the same for five checks 100 ms apart (on a loaded machine the first layout takes a while, and
// a measurement taken before it settles is not the layout to restore). False after ten seconds.
bool settled(MainWindow& w)
{
    QSize window, view;
    QByteArray state;
    int same = 0;
    for (int i = 0; i < 100 && same < 5; ++i) {
        QTest::qWait(100);
        const QSize nowWindow = w.size(), nowView = w.view()->size();
        const QByteArray nowState = w.saveState();
        same = (nowWindow == window && nowView == view && nowState == state) ? same + 1 : 0;
        window = nowWindow;
        view = nowView;
        state = nowState;
    }
    return same >= 5;
}

// A window on this screen with `name` open (a path under presets/), its layout settled.
[[nodiscard]] bool showWith(MainWindow& w, const QString& name)
{
    w.setQuestions(nullptr);
    w.show();
    return QTest::qWaitForWindowExposed(&w) && w.openPreset(preset(name.toLatin1().constData()), 1) && settled(w);
}
} // namespace

class TestLayout : public QObject {
    Q_OBJECT
private slots:
    void initTestCase()
    {
        QLocale::setDefault(QLocale::c());
        QCoreApplication::setOrganizationName("hbac-workbench-layout-tests");
        QSettings().clear();
    }

    void cleanup() { QSettings().clear(); }

    // A first launch on this screen: nothing off-screen, no dock squeezed below its minimum.
    void firstLaunchFitsTheScreen()
    {
        MainWindow w;
        QVERIFY(showWith(w, "lessons/3-two-level-phases.json"));
        const QRect screen = w.screen()->availableGeometry();
        if (qEnvironmentVariableIsSet("HBAC_LAYOUT_DEBUG")) {
            qInfo() << "window" << w.geometry() << "min" << w.minimumSizeHint() << w.minimumSize();
            for (const QWidget* c : w.findChildren<QWidget*>())
                if (c->isVisible() && (qobject_cast<const QDockWidget*>(c) || c->minimumSizeHint().height() > 150))
                    qInfo() << c->metaObject()->className() << c->objectName() << c->geometry() << "min" << c->minimumSizeHint() << c->minimumSize();
        }
        QVERIFY2(screen.contains(w.frameGeometry()), qPrintable(describe(w)));
        for (const QDockWidget* d : w.findChildren<QDockWidget*>())
            if (d->isVisible() && !d->isFloating() && !d->visibleRegion().isEmpty()) { // shown, not a hidden tab
                QVERIFY2(d->width() >= d->minimumSizeHint().width() && d->height() >= d->minimumSizeHint().height(),
                         qPrintable(d->objectName()));
                QVERIFY2(screen.contains(QRect(d->mapToGlobal(QPoint(0, 0)), d->size())),
                         qPrintable(d->objectName() + " is off-screen: " + describe(w)));
            }
        // The cart-pole view is the window's centre, not a strip.
        QVERIFY2(w.view()->height() >= screen.height() / 4, qPrintable(QString::number(w.view()->height())));
    }

    // The normal layout can be read on a small screen (900 px tall or less: 1024×768, 1280×720):
    // the right column's panels are tabs of it, the lesson shows at least 8 lines, the Parameters
    // dock at least 6 whole fields, and the phase buttons are in view, not scrolled away (Lessons
    // 3, 4 and 6). On a larger screen the Preset, Lesson and Phases panels are stacked, all in view.
    void normalLayoutCanBeRead_data()
    {
        QTest::addColumn<QString>("lesson");
        QTest::newRow("lesson 3") << "lessons/3-two-level-phases.json";
        QTest::newRow("lesson 4") << "lessons/4-response-induction.json";
        QTest::newRow("lesson 6") << "lessons/6-three-level-cascade.json";
    }

    void normalLayoutCanBeRead()
    {
        QFETCH(QString, lesson);
        MainWindow w;
        QVERIFY(showWith(w, lesson));
        auto* presetDock = w.findChild<QDockWidget*>("presetDock");
        auto* lessonDock = w.findChild<QDockWidget*>("lessonDock");
        auto* phasesDock = w.findChild<QDockWidget*>("phasesDock");
        if (w.screen()->availableGeometry().height() > 900) {
            QVERIFY(w.tabifiedDockWidgets(lessonDock).isEmpty());
            for (QDockWidget* d : {presetDock, lessonDock, phasesDock})
                QVERIFY2(!d->visibleRegion().isEmpty(), qPrintable(d->objectName()));
            return;
        }
        QCOMPARE(w.tabifiedDockWidgets(lessonDock).size(), 3); // Preset, Phases, Parameters
        auto* lessonPanel = w.findChild<LessonPanel*>();
        QVERIFY(lessonPanel);
        QTextBrowser* text = lessonPanel->browser();
        QTRY_VERIFY(text->isVisible() && !text->visibleRegion().isEmpty());
        const int lines = text->viewport()->visibleRegion().boundingRect().height() / QFontMetrics(text->font()).lineSpacing();
        QVERIFY2(lines >= 8, qPrintable(QString("the lesson shows %1 lines; %2").arg(lines).arg(describe(w))));
        // The phase buttons, whole and in view.
        phasesDock->raise();
        auto* advance = w.findChild<QPushButton*>("advancePhase");
        auto* automatic = w.findChild<QCheckBox*>("autoSwitch");
        QTRY_VERIFY(advance->isVisible());
        for (QWidget* b : {static_cast<QWidget*>(advance), static_cast<QWidget*>(automatic)})
            QTRY_VERIFY2(b->visibleRegion().boundingRect() == b->rect(),
                         qPrintable(b->objectName() + " is not whole in view: " + describe(w)));
        // Six whole fields of the Parameters dock.
        w.findChild<QDockWidget*>("parametersDock")->raise();
        const auto wholeFields = [&w] {
            int n = 0;
            for (QWidget* f : w.findChild<ParameterPanel*>()->findChildren<QWidget*>())
                if ((qobject_cast<QAbstractSpinBox*>(f) || qobject_cast<QLineEdit*>(f) || qobject_cast<QComboBox*>(f))
                    && f->isVisible() && f->visibleRegion().boundingRect() == f->rect())
                    ++n;
            return n;
        };
        QTRY_VERIFY2(wholeFields() >= 6, qPrintable(QString("%1 whole fields; %2").arg(wholeFields()).arg(describe(w))));
    }

    // Nothing cut or scrolled, in the normal layout and in presenter mode (Lessons 3, 4 and 6):
    // every visible label shows its whole text (or wraps it), every tab bar its whole tab titles,
    // every dock its whole title; in presenter mode no visible scroll area shows a scroll bar.
    void nothingIsCutOrScrolled_data()
    {
        QTest::addColumn<QString>("lesson");
        QTest::addColumn<bool>("presenting");
        for (const char* l : {"lessons/3-two-level-phases.json", "lessons/4-response-induction.json",
                              "lessons/6-three-level-cascade.json"})
            for (bool p : {false, true})
                QTest::addRow("%s%s", l + 8, p ? ", presenter" : "") << QString(l) << p;
    }

    void nothingIsCutOrScrolled()
    {
        QFETCH(QString, lesson);
        QFETCH(bool, presenting);
        MainWindow w;
        QVERIFY(showWith(w, lesson));
        if (presenting) {
            w.findChild<QAction*>("presenterMode")->trigger();
            QVERIFY(settled(w));
        }
        const auto shown = [](const QWidget* c) { return c->isVisible() && !c->visibleRegion().isEmpty(); };
        QStringList cut;
        for (const QLabel* l : w.findChildren<QLabel*>()) {
            if (!shown(l) || l->wordWrap() || l->text().isEmpty() || Qt::mightBeRichText(l->text()))
                continue;
            const int needed = l->fontMetrics().horizontalAdvance(l->text());
            if (needed > l->contentsRect().width() + 1)
                cut << QString("label '%1' needs %2 px, has %3").arg(l->text()).arg(needed).arg(l->contentsRect().width());
        }
        // A tab is cut when it is narrower than its title (the style elides it) or off the bar.
        for (const QTabBar* b : w.findChildren<QTabBar*>())
            for (int i = 0; shown(b) && i < b->count(); ++i) {
                const int needed = b->fontMetrics().horizontalAdvance(b->tabText(i)) + 8;
                if (b->tabRect(i).width() < needed || b->tabRect(i).right() > b->width())
                    cut << QString("tab '%1' needs %2 px, has %3").arg(b->tabText(i)).arg(needed).arg(b->tabRect(i).width());
            }
        for (QDockWidget* d : w.findChildren<QDockWidget*>()) {
            if (!shown(d) || !w.tabifiedDockWidgets(d).isEmpty())
                continue; // a tab's title is its tab
            const int needed = d->fontMetrics().horizontalAdvance(d->windowTitle()) + 3 * d->fontMetrics().height();
            if (needed > d->width())
                cut << QString("dock title '%1' needs %2 px, has %3").arg(d->windowTitle()).arg(needed).arg(d->width());
        }
        if (presenting)
            for (const QAbstractScrollArea* a : w.findChildren<QAbstractScrollArea*>())
                if (shown(a) && (a->verticalScrollBar()->isVisible() || a->horizontalScrollBar()->isVisible()))
                    cut << QString("%1 '%2' scrolls").arg(a->metaObject()->className(), a->objectName());
        QVERIFY2(cut.isEmpty(), qPrintable(cut.join("; ") + "; " + describe(w)));
    }

    // Presenter mode keeps the window within the screen, gives the view more room, and can be
    // read from the back of a room (Lessons 3 and 4: with and without induction): the plots of
    // the whole run (steps per trial, and δ_i beside it with induction) each whole, at least
    // 220 px tall, their tick labels at least 14 px; eight lines of the lesson; the heading over
    // the cart-pole whole; the run's and the phase's controls on the toolbar, in view. Leaving
    // it restores the layout as it was.
    void presenterModeFitsAndRestores_data()
    {
        QTest::addColumn<QString>("lesson");
        QTest::addColumn<bool>("induction");
        QTest::newRow("lesson 3") << "lessons/3-two-level-phases.json" << false;
        QTest::newRow("lesson 4") << "lessons/4-response-induction.json" << true;
    }

    void presenterModeFitsAndRestores()
    {
        QFETCH(QString, lesson);
        QFETCH(bool, induction);
        MainWindow w;
        QVERIFY(showWith(w, lesson));
        const QRect screen = w.screen()->availableGeometry();
        const QSize windowBefore = w.size();
        const QSize viewBefore = w.view()->size();
        const QByteArray stateBefore = w.saveState();
        QAction* presenter = w.findChild<QAction*>("presenterMode");
        QVERIFY(presenter);
        presenter->trigger();
        QVERIFY(settled(w)); // the new layout, whatever the machine's load
        if (qEnvironmentVariableIsSet("HBAC_LAYOUT_DEBUG")) {
            qInfo() << "presenter window" << w.geometry() << "min" << w.minimumSizeHint();
            for (const QWidget* c : w.findChildren<QWidget*>())
                if (c->isVisible() && !c->visibleRegion().isEmpty() && (qobject_cast<const QDockWidget*>(c) || c->minimumSizeHint().height() > 100))
                    qInfo() << c->metaObject()->className() << c->objectName() << c->geometry() << "min" << c->minimumSizeHint();
        }
        QTRY_VERIFY2_WITH_TIMEOUT(screen.contains(w.frameGeometry()), qPrintable(describe(w)), 2000);
        QVERIFY2(area(w.view()) > viewBefore.width() * viewBefore.height() / 2,
                 qPrintable(QString("view %1x%2 in presenter mode, %3x%4 before")
                                .arg(w.view()->width())
                                .arg(w.view()->height())
                                .arg(viewBefore.width())
                                .arg(viewBefore.height())));
        QVERIFY2(w.view()->height() >= 200, qPrintable(QString::number(w.view()->height())));
        // The plots of the whole run only, each whole, not scrolled out of the dock, and large.
        QVERIFY(w.plots()->compact() && !w.plots()->valuePlot()->isVisible());
        QCOMPARE(w.plots()->deltaPlot()->isVisible(), induction);
        QList<QCustomPlot*> shown{w.plots()->stepsPlot()};
        if (induction)
            shown << w.plots()->deltaPlot();
        for (QCustomPlot* p : shown) {
            const auto whole = [p] { return p->visibleRegion().boundingRect() == p->rect(); };
            QTRY_VERIFY2_WITH_TIMEOUT(whole(), qPrintable(QString("%1 %2x%3, %4x%5 of it shown; plots %6x%7")
                                                              .arg(p->objectName()).arg(p->width()).arg(p->height())
                                                              .arg(p->visibleRegion().boundingRect().width())
                                                              .arg(p->visibleRegion().boundingRect().height())
                                                              .arg(w.plots()->width()).arg(w.plots()->height())),
                                      2000);
            QVERIFY2(p->height() >= MainWindow::kPresenterPlotHeight, qPrintable(QString::number(p->height())));
            QVERIFY2(p->width() >= 240, qPrintable(QString::number(p->width())));
            QVERIFY2(QFontInfo(p->xAxis->tickLabelFont()).pixelSize() >= 14 && QFontInfo(p->yAxis->tickLabelFont()).pixelSize() >= 14,
                     qPrintable(QString::number(QFontInfo(p->xAxis->tickLabelFont()).pixelSize())));
        }
        // Eight lines of the lesson, in view.
        QTextBrowser* text = w.findChild<LessonPanel*>()->browser();
        QTRY_VERIFY(text->isVisible() && !text->visibleRegion().isEmpty());
        const int lines = text->viewport()->visibleRegion().boundingRect().height() / QFontMetrics(text->font()).lineSpacing();
        QVERIFY2(lines >= 8, qPrintable(QString("the lesson shows %1 lines; %2").arg(lines).arg(describe(w))));
        // The heading over the cart-pole whole, and the controls in view on the toolbar.
        w.view()->repaint();
        QCOMPARE(w.view()->shownHeading(), w.view()->heading());
        QVERIFY2(w.view()->pivot().y() - w.view()->poleLengthPixels() >= w.view()->textBottom(),
                 qPrintable(QString("an upright pole reaches y = %1, the text y = %2")
                                .arg(w.view()->pivot().y() - w.view()->poleLengthPixels())
                                .arg(w.view()->textBottom())));
        auto* bar = w.findChild<QToolBar*>("runToolBar");
        QVERIFY(bar);
        for (const char* name : {"start", "pause", "step", "reset", "advancePhaseAction"}) {
            QWidget* b = bar->widgetForAction(w.findChild<QAction*>(name));
            QVERIFY2(b && b->isVisible() && b->visibleRegion().boundingRect() == b->rect(),
                     qPrintable(QString("%1 is not whole on the toolbar: %2").arg(name, describe(w))));
        }
        QVERIFY(w.findChild<QAction*>("advancePhaseAction")->isEnabled());
        presenter->trigger();
        QVERIFY(settled(w)); // the new layout, whatever the machine's load
        QVERIFY(!w.plots()->compact() && w.plots()->valuePlot()->isVisible());
        QVERIFY2(screen.contains(w.frameGeometry()), qPrintable(describe(w)));
        // Restored once the layout has settled (within four seconds even under the sanitizers).
        QTRY_COMPARE_WITH_TIMEOUT(w.size(), windowBefore, 4000);
        QTRY_COMPARE_WITH_TIMEOUT(w.view()->size(), viewBefore, 4000);
        QTRY_COMPARE_WITH_TIMEOUT(w.saveState(), stateBefore, 4000);
    }
};

QTEST_MAIN(TestLayout)
#include "tst_layout.moc"
