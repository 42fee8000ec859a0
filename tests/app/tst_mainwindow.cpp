// The workbench through its real widgets: run controls, live parameters, the phase stepper, the
// plots, closing while training, and the cart-pole drawing.
#include "CartPoleView.h"
#include "ExperimentsPanel.h"
#include "LessonPanel.h"
#include "NetworkInspector.h"
#include "StudyChart.h"
#include "SweepCharts.h"
#include "SweepTableModel.h"
#include "hbac/SweepReport.hpp"
#include "MainWindow.h"
#include "ParameterPanel.h"
#include "RolesDialog.h"
#include "PhaseStepper.h"
#include "TrainingPlots.h"
#include "TrainingWorker.h"
#include "WorkerClient.h"

#include <qcustomplot.h>

#include <QtTest>
#include <QTextDocument>
#include <QHeaderView>
#include <QScrollBar>
#include <QContextMenuEvent>
#include <QWheelEvent>
#include <QTimer>
#include <QMessageBox>
#include <QPushButton>
#include <QGroupBox>
#include <QComboBox>

#include <QDoubleSpinBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QApplication>
#include <QClipboard>
#include <QGuiApplication>
#include <QMenuBar>
#include <QRegularExpression>
#include <QTextBrowser>
#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <QTabWidget>
#include <QSettings>
#include <QTableWidget>
#include <QGroupBox>
#include <QLabel>
#include <QPlainTextEdit>
#include <QProcess>
#include <QProgressBar>
#include <QStatusBar>
#include <QPushButton>
#include <QGroupBox>
#include <QComboBox>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QToolBar>
#include <QToolButton>

#include "hbac/AgentFile.hpp"
#include "hbac/Roles.hpp"
#include "hbac/GridSweep.hpp"
#include "hbac/PaperTables.hpp"
#include "hbac/LearningCurve.hpp"
#include "hbac/Statistics.hpp"
#include "hbac/Version.hpp"

#include <cmath>
#include <functional>

namespace {
/// The words of a command line as a POSIX shell splits it: spaces between words, single quotes
/// taken literally, a backslash escaping the next character (QProcess::splitCommand knows only
/// double quotes).
QStringList shellWords(const QString& line)
{
    QStringList words;
    QString word;
    bool inWord = false;
    for (qsizetype i = 0; i < line.size(); ++i) {
        const QChar ch = line[i];
        if (ch == '\'' ) {
            const qsizetype end = line.indexOf('\'', i + 1);
            word += line.mid(i + 1, end - i - 1);
            i = end;
            inWord = true;
        } else if (ch == '\\' && i + 1 < line.size()) {
            word += line[++i];
            inWord = true;
        } else if (ch == ' ') {
            if (inWord)
                words << word;
            word.clear();
            inWord = false;
        } else {
            word += ch;
            inWord = true;
        }
    }
    if (inWord)
        words << word;
    return words;
}

QString preset(const char* name)
{
    return QStringLiteral(HBAC_SOURCE_DIR "/presets/") + QString::fromLatin1(name);
}

QToolButton* buttonFor(MainWindow& w, const char* action)
{
    auto* a = w.findChild<QAction*>(action);
    auto* bar = w.findChild<QToolBar*>("runToolBar");
    return a && bar ? qobject_cast<QToolButton*>(bar->widgetForAction(a)) : nullptr;
}

/// The window's questions answered by the test: each answer replaceable, by default to go on
/// (discard, quit) without a path and without showing the error.
struct Answers final : MainWindow::Questions {
    std::function<MainWindow::UnsavedAnswer(const QString&)> unsaved = [](const QString&) {
        return MainWindow::UnsavedAnswer::Discard;
    };
    std::function<QString()> savePath = [] { return QString(); };
    std::function<bool(int)> loseSweeps = [](int) { return true; };
    std::function<void(const QString&, const QString&)> error = [](const QString&, const QString&) {};
    MainWindow::UnsavedAnswer askUnsaved(const QString& what) override { return unsaved(what); }
    QString askSavePath() override { return savePath(); }
    bool confirmLoseSweeps(int sweeps) override { return loseSweeps(sweeps); }
    void showError(const QString& title, const QString& message) override { error(title, message); }
};

/// The test's answers of `w`, installed on first use in place of the window's dialogs.
Answers& answers(MainWindow& w)
{
    auto* a = dynamic_cast<Answers*>(w.questions());
    if (!a) {
        auto owned = std::make_unique<Answers>();
        a = owned.get();
        w.setQuestions(std::move(owned));
    }
    return *a;
}

/// Waits until the window has shown a snapshot satisfying `pred`.
bool waitFor(MainWindow& w, const std::function<bool(const Snapshot&)>& pred, int ms = 10000)
{
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) {
        if (pred(w.lastSnapshot()))
            return true;
        QTest::qWait(10);
    }
    return pred(w.lastSnapshot());
}
/// Waits for every call already queued to the worker to have run and for what it sent back to
/// have been delivered: after it, a check that something did *not* happen is not a race.
void drain(MainWindow& w)
{
    for (int round = 0; round < 2; ++round) {
        QMetaObject::invokeMethod(w.worker(), [] {}, Qt::BlockingQueuedConnection);
        QCoreApplication::sendPostedEvents();
        QCoreApplication::processEvents();
    }
}

/// Lets pending layout, palette and paint requests run (no timer involved).
void flushEvents()
{
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
}
} // namespace

class TestMainWindow : public QObject {
    Q_OBJECT
private slots:
    void initTestCase()
    {
        QLocale::setDefault(QLocale::c());
        // Settings of this test run stay out of the user's.
        QCoreApplication::setOrganizationName("hbac-workbench-tests");
        QSettings().clear();
    }

    void runControlsDriveTheWorker()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        // Spies listen on the window, whose signals come on this thread (the worker's signals
        // arrive on its own thread).
        QSignalSpy snapshots(&w, &MainWindow::snapshotShown);
        QSignalSpy running(&w, &MainWindow::runningChanged);
        QVERIFY(w.openPreset(preset("table2-indirect-erl.json"), 3));
        w.show();
        QTRY_VERIFY_WITH_TIMEOUT(snapshots.count() > 0, 5000);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps == 0 && s.phases.size() == 4; }));

        QToolButton* step = buttonFor(w, "step");
        QVERIFY(step);
        QTest::mouseClick(step, Qt::LeftButton);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps == 1; }));
        QTest::mouseClick(step, Qt::LeftButton);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps == 2; }));

        QTest::mouseClick(buttonFor(w, "stepTrial"), Qt::LeftButton);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials == 1 && s.stepInTrial == 0; }));

        w.setSpeedText("max");
        QTest::mouseClick(buttonFor(w, "start"), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(running.count() > 0, 5000);
        QCOMPARE(running.first().at(0).toBool(), true);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.running && s.totalSteps > 5000; }));
        QTest::mouseClick(buttonFor(w, "pause"), Qt::LeftButton);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.running; }));
        const qint64 paused = w.lastSnapshot().totalSteps;
        drain(w);
        QCOMPARE(w.worker()->stepsDone(), paused);

        QTest::mouseClick(buttonFor(w, "reset"), Qt::LeftButton);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps == 0 && s.trials == 0; }));
    }

    void pretrainingGoesFirstAtFullSpeed()
    {
        // The single level's model pretraining (1,000 samples, 30 passes) is not plant time of
        // the run: at 1× it still takes a moment, and the view says what is happening meanwhile.
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 1));
        w.setSpeedText("1");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QCOMPARE(w.lastSnapshot().pretrainingLeft, qint64(31000));
        QVERIFY2(w.view()->frame().note.contains("steps left"), qPrintable(w.view()->frame().note));
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.pretrainingLeft == 0 && s.totalSteps > 0; }));
        QVERIFY(w.view()->frame().note.isEmpty());
        QMetaObject::invokeMethod(w.worker(), "pause");
        // Step also runs what is left of it first: one control step, not one pretraining step.
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 2));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.pretrainingLeft == 31000; }));
        QMetaObject::invokeMethod(w.worker(), "stepOnce");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps == 1; }));
        QCOMPARE(w.lastSnapshot().pretrainingLeft, qint64(0));
    }

    void realTimePlaybackFollowsThePlantClock()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 1));
        w.setSpeedText("1");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        // Played at speed 1, 25 steps of a 25 Hz plant take at least a second: a busy machine
        // can only make them slower, so only the bound that holds on any machine is asserted,
        // after waiting for the steps themselves.
        QElapsedTimer clock;
        clock.start();
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps >= 25; }, 600000));
        const double seconds = static_cast<double>(clock.elapsed()) / 1000.0;
        QMetaObject::invokeMethod(w.worker(), "pause");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.running; }));
        QVERIFY2(seconds >= 0.9, qPrintable(QString("25 steps in %1 s: faster than the plant's clock").arg(seconds)));
    }

    void parameterEditReachesTheRunningEngine()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("ri-indirect.json"), 2));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        w.setSpeedText("max");
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.running && s.totalSteps > 1000; }));
        QSignalSpy applied(&w, &MainWindow::parameterApplied);
        QVERIFY(w.parameters()->editor("ri.k1"));
        QVERIFY(w.parameters()->enter("ri.k1", "0.5"));
        QTRY_VERIFY_WITH_TIMEOUT(applied.count() > 0, 5000);
        QCOMPARE(applied.last().at(0).toString(), QString("ri.k1"));
        QCOMPARE(applied.last().at(1).toBool(), true);
        QVERIFY(applied.last().at(2).toString().isEmpty());
        QString value;
        QMetaObject::invokeMethod(w.worker(), "engineParameter", Qt::BlockingQueuedConnection,
                                  Q_RETURN_ARG(QString, value), Q_ARG(QString, "ri.k1"));
        QCOMPARE(value.toDouble(), 0.5);
        QVERIFY(w.lastSnapshot().running); // no reset happened
        // An edit that cannot apply live says so.
        auto* period = w.parameters()->editor("hierarchy.period");
        QVERIFY(period);
        QVERIFY(period->toolTip().contains("reset"));
    }

    // The Parameters dock applies a typed value exactly as typed, or refuses it under the field
    // with the reason and the range and keeps the value in force; edits are marked, undone,
    // redone and reverted, and every step reaches the engine.
    void everyPanelNameBringsItsPanelForward()
    {
        // hbac --panel NAME: each name brings its dock to the front of its tabs (the experiments'
        // views their tab of the Experiments panel); an unknown name is refused.
        MainWindow w;
        w.setQuestions(nullptr);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        const QMap<QString, QString> docks{{"table", "experimentsDock"}, {"curves", "experimentsDock"},
                                           {"heatmap", "experimentsDock"}, {"log", "eventLogDock"}};
        for (const QString& name : MainWindow::panelNames()) {
            QVERIFY2(w.showPanel(name), qPrintable(name));
            auto* d = w.findChild<QDockWidget*>(docks.value(name, name + "Dock"));
            QVERIFY2(d, qPrintable(name));
            QTRY_VERIFY2_WITH_TIMEOUT(d->widget()->isVisible(), qPrintable(name), 5000);
        }
        QVERIFY(!w.showPanel("logs"));
        QVERIFY(!w.showPanel(""));
    }

    void parameterFormAppliesExactlyOrRefuses()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("ri-indirect.json"), 2));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QTRY_VERIFY_WITH_TIMEOUT(w.parameters()->editor("ri.k1") != nullptr, 5000);
        ParameterPanel* p = w.parameters();
        auto engine = [&w](const char* key) {
            QString value;
            QMetaObject::invokeMethod(w.worker(), "engineParameter", Qt::BlockingQueuedConnection,
                                      Q_RETURN_ARG(QString, value), Q_ARG(QString, QString(key)));
            return value;
        };
        const QString rate0 = engine("levels[0].action.learning_rate");
        QCOMPARE(rate0.toDouble(), 0.01);
        // Refused, each with a message naming the key and what it takes; nothing changes.
        const QList<QPair<const char*, const char*>> bad{
            {"levels[0].action.learning_rate", "1000000"}, {"levels[0].action.learning_rate", "99"},
            {"levels[0].action.learning_rate", "abc"},     {"levels[0].action.learning_rate", ""},
            {"levels[0].action.learning_rate", "nan"},     {"levels[0].noise", "-1"},
            {"levels[0].gamma", "1"},                      {"hierarchy.periods[0]", "1.5"},
            {"ri.k1", "1e400"},                      {"ri.k2", "0"}};
        for (const auto& [key, text] : bad) {
            const QString before = p->editor(key)->text();
            QVERIFY2(!p->enter(key, text), qPrintable(QString("%1=%2 was applied").arg(key, text)));
            QVERIFY2(p->error(key).contains(key), qPrintable(p->error(key)));
            QVERIFY2(p->error(key).contains("Kept " + before), qPrintable(p->error(key)));
            QCOMPARE(p->editor(key)->text(), before);
            QVERIFY(!p->isModified(key));
            QVERIFY(w.findChild<QLabel*>(QString("error:") + key)->isVisibleTo(p));
        }
        QVERIFY(p->error("levels[0].action.learning_rate").contains("[0, 10]") || p->error("levels[0].action.learning_rate").contains("number"));
        QCOMPARE(engine("levels[0].action.learning_rate"), rate0);
        QCOMPARE(p->undoStack()->count(), 0);
        // Applied exactly: no rounding to a few decimals, no clamping.
        QVERIFY(p->enter("levels[0].action.learning_rate", "0.0005"));
        QVERIFY(p->error("levels[0].action.learning_rate").isEmpty());
        QCOMPARE(engine("levels[0].action.learning_rate").toDouble(), 0.0005);
        QCOMPARE(p->editor("levels[0].action.learning_rate")->text(), QString("0.0005"));
        QVERIFY(p->isModified("bac.action.learning_rate")); // by its alias too
        QVERIFY(w.findChild<QToolButton*>("revert:levels[0].action.learning_rate")->isEnabled());
        QVERIFY(p->enter("ri.k2", "1e-6"));
        QCOMPARE(engine("ri.k2").toDouble(), 1e-6);
        QVERIFY(p->enter("ri.k1", "150"));
        QCOMPARE(engine("ri.k1").toDouble(), 150.0);
        QCOMPARE(p->undoStack()->count(), 3);
        // Undo (Ctrl+Z in the Edit menu) and redo reach the engine too.
        w.findChild<QAction*>("undoParameter")->trigger();
        QCOMPARE(engine("ri.k1").toDouble(), 0.35);
        QCOMPARE(p->editor("ri.k1")->text(), QString("0.35"));
        QVERIFY(!p->isModified("ri.k1"));
        w.findChild<QAction*>("redoParameter")->trigger();
        QCOMPARE(engine("ri.k1").toDouble(), 150.0);
        // The dock's own Undo and Redo buttons do the same, and are enabled only when there is
        // something to undo or redo.
        auto* undoButton = p->findChild<QToolButton*>("undoEdit");
        auto* redoButton = p->findChild<QToolButton*>("redoEdit");
        QVERIFY(undoButton && redoButton);
        QVERIFY(undoButton->isEnabled() && !redoButton->isEnabled());
        QTest::mouseClick(undoButton, Qt::LeftButton);
        QCOMPARE(engine("ri.k1").toDouble(), 0.35);
        QVERIFY(redoButton->isEnabled());
        QTest::mouseClick(undoButton, Qt::LeftButton);
        QTest::mouseClick(undoButton, Qt::LeftButton);
        QCOMPARE(engine("levels[0].action.learning_rate"), rate0);
        QVERIFY(!undoButton->isEnabled() && redoButton->isEnabled());
        for (int k = 0; k < 3; ++k)
            QTest::mouseClick(redoButton, Qt::LeftButton);
        QVERIFY(undoButton->isEnabled() && !redoButton->isEnabled());
        QCOMPARE(engine("ri.k1").toDouble(), 150.0);
        QCOMPARE(engine("ri.k2").toDouble(), 1e-6);
        QCOMPARE(engine("levels[0].action.learning_rate").toDouble(), 0.0005);
        QCOMPARE(p->editor("ri.k1")->text(), QString("150"));
        // Revert one, then all; both undoable.
        p->revert("ri.k2");
        QCOMPARE(engine("ri.k2").toDouble(), 0.2); // the preset's
        QVERIFY(!p->isModified("ri.k2"));
        w.findChild<QAction*>("revertParameters")->trigger();
        QCOMPARE(engine("ri.k1").toDouble(), 0.35);
        QCOMPARE(engine("bac.action.learning_rate").toDouble(), 0.01);
        for (const QString& key : p->keys())
            QVERIFY2(!p->isModified(key), qPrintable(key));
        p->undoStack()->undo(); // undoes "revert all" in one step
        QCOMPARE(engine("ri.k1").toDouble(), 150.0);
        QCOMPARE(engine("bac.action.learning_rate").toDouble(), 0.0005);
        // A reset keeps the edits and their marks: "modified" is against the preset as opened.
        w.findChild<QAction*>("reset")->trigger();
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps == 0; }));
        QTRY_VERIFY_WITH_TIMEOUT(p->editor("ri.k1") && p->editor("ri.k1")->text() == "150", 5000);
        QVERIFY(p->isModified("ri.k1"));
        // Labels are words grouped by level, the key in the tooltip; on-reset keys say so.
        QVERIFY(!w.findChildren<QGroupBox*>().isEmpty());
        QStringList groups;
        for (const QGroupBox* g : p->findChildren<QGroupBox*>())
            groups << g->title();
        QVERIFY2(groups.contains("Low level (level 1)") && groups.contains("High level (level 2)")
                     && groups.contains("Response Induction"),
                 qPrintable(groups.join(", ")));
        QVERIFY(p->editor("bac2.gamma")->toolTip().contains("key: levels[1].gamma (formerly bac2.gamma)"));
        QCOMPARE(ParameterPanel::label("bac2.gamma"), QString::fromUtf8("Discount γ"));
        QVERIFY(p->editor("hierarchy.period")->toolTip().contains("when the run is reset"));
        QVERIFY(!p->editor("ri.k1")->toolTip().contains("when the run is reset"));
        // Each row shows its key beside its label (lessons and the command line use keys), and
        // no literal underscore outside it: k₁, not k1 or k_1.
        int rows = 0;
        for (const QLabel* l : p->findChildren<QLabel*>()) {
            if (!l->objectName().startsWith("label:"))
                continue;
            const QString key = l->objectName().mid(6);
            QTextDocument doc;
            doc.setHtml(l->text());
            const QString shown = doc.toPlainText();
            QVERIFY2(shown.endsWith(" " + key), qPrintable(shown));
            QVERIFY2(!shown.chopped(key.size()).contains('_'), qPrintable(shown));
            ++rows;
        }
        QVERIFY(rows >= 6);
        QTextDocument k1;
        k1.setHtml(p->findChild<QLabel*>("label:ri.k1")->text());
        QVERIFY2(k1.toPlainText().contains(QString::fromUtf8("k₁, the plan")), qPrintable(k1.toPlainText()));
    }

    // A sweep after edits in the Parameters dock runs what the window runs: the same as
    // `hbac-cli sweep --set` with those values, and its row says which values it used.
    void sweepAfterADockEditEqualsTheCommandLine()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case6-direct-17hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QTRY_VERIFY_WITH_TIMEOUT(w.parameters()->editor("bac.noise") != nullptr, 5000);
        QSignalSpy applied(&w, &MainWindow::parameterApplied);
        QVERIFY(w.parameters()->enter("bac.noise", "0.1"));
        QVERIFY(w.parameters()->enter("bac.gamma", "0.9"));
        QVERIFY(w.parameters()->enter("bac.noise", "0.15")); // the latest value of a key counts
        QTRY_VERIFY_WITH_TIMEOUT(applied.count() == 3, 5000);
        ExperimentsPanel* e = w.experiments();
        auto* overrides = e->findChild<QLineEdit*>("overrides");
        QVERIFY(overrides);
        QCOMPARE(overrides->text(), QString("levels[0].gamma=0.9 levels[0].noise=0.15"));
        QSignalSpy done(e, &ExperimentsPanel::finished);
        QVERIFY(e->runSweep(1, 6));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 60000);
        QVERIFY(e->tableModel()->text(0, 0).contains("levels[0].gamma=0.9 levels[0].noise=0.15"));
        QProcess cli;
        cli.start(QStringLiteral(HBAC_CLI), {"sweep", "--preset", preset("table1-case6-direct-17hz.json"), "--seeds", "1-6",
                                             "--set", "levels[0].gamma=0.9", "--set", "levels[0].noise=0.15", "--curves"});
        QVERIFY(cli.waitForFinished(120000));
        QCOMPARE(cli.exitCode(), 0);
        const nlohmann::json expected = nlohmann::json::parse(cli.readAllStandardOutput().toStdString());
        const nlohmann::json& got = e->results().at(0);
        QCOMPARE(got["successes"], expected["successes"]);
        QVERIFY(got["runs"] == expected["runs"]);
        // Reverting the edits in the dock takes them out of the next sweep.
        w.parameters()->revertAll();
        QTRY_VERIFY_WITH_TIMEOUT(overrides->text().isEmpty(), 5000);
    }

    void phaseStepperAdvancesTheEngine()
    {
        MainWindow w;
        QVERIFY(w.openPreset(preset("table2-indirect-erl.json"), 4));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.phases.size() == 4 && s.phaseIndex == 0; }));
        QPushButton* advance = w.phaseStepper()->advanceButton();
        QVERIFY(advance->isEnabled());
        QTest::mouseClick(advance, Qt::LeftButton);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.phaseIndex == 1; }));
        QCOMPARE(w.lastSnapshot().phases[0].endedBy, std::string("caller"));
        QTest::mouseClick(advance, Qt::LeftButton);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.phaseIndex == 2; }));
        QCOMPARE(w.phaseStepper()->current(), 2);
    }

    void threeLevelsInTheDocksAndTheLesson()
    {
        // The three-level cascade's lesson: six phases in the Phases dock, each described for its
        // level, the lesson following the run to phase VI, and level 3's networks in the inspector.
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("lessons/6-three-level-cascade.json"), 1));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.phases.size() == 6 && s.phaseIndex == 0; }));
        const Snapshot s = w.lastSnapshot();
        QCOMPARE(s.phases[5].name, std::string("VI"));
        QCOMPARE(s.phaseDescriptions.size(), 6);
        QVERIFY(s.phaseDescriptions[3].contains("level 2"));
        QVERIFY(s.phaseDescriptions[3].contains("track_x_dot"));
        QVERIFY(s.phaseDescriptions[5].startsWith("level 3"));
        QStringList shown;
        for (const QLabel* l : w.phaseStepper()->findChildren<QLabel*>())
            shown << l->text();
        QVERIFY2(shown.join(" ").contains("Phase VI"), qPrintable(shown.join(" | ")));
        QTRY_COMPARE_WITH_TIMEOUT(w.lesson()->phase(), QString("I"), 5000);
        for (int k = 1; k <= 5; ++k) {
            QTest::mouseClick(w.phaseStepper()->advanceButton(), Qt::LeftButton);
            QVERIFY(waitFor(w, [k](const Snapshot& snap) { return snap.phaseIndex == k; }));
        }
        QTRY_COMPARE_WITH_TIMEOUT(w.lesson()->phase(), QString("VI"), 5000);
        QVERIFY(w.lesson()->currentStepText().contains("eq. 22"));
        QVERIFY(w.phaseStepper()->current() == 5);
        // Level 3's parameters are in the Parameters dock, the level-2 ones as before.
        for (const char* key : {"hierarchy.periods[1]", "levels[2].gamma", "levels[2].action.learning_rate", "levels[1].gamma"})
            QVERIFY2(w.parameters()->keys().contains(key), key);
        QVERIFY(!w.parameters()->keys().contains("ri.diversity"));
        QVERIFY(w.showPanel("inspector"));
        NetworkInspector* n = w.inspector();
        n->setSelection(3, "action");
        QMetaObject::invokeMethod(w.worker(), "start");
        QTRY_VERIFY_WITH_TIMEOUT(n->currentView().available && n->currentView().level == 3, 5000);
        QCOMPARE(n->currentView().levels, 3);
        QMetaObject::invokeMethod(w.worker(), "pause");
    }

    void fourLevelsInEveryDock()
    {
        // Built from the list of levels: eight phases, each described for its level; level 4's
        // keys in a group of their own; level 4's networks in the inspector, level 5 not in it.
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("four-level-cascade.json"), 1));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.phases.size() == 8 && s.phaseIndex == 0; }));
        const Snapshot s = w.lastSnapshot();
        QCOMPARE(s.phases[7].name, std::string("VIII"));
        QCOMPARE(s.phaseDescriptions.size(), 8);
        QVERIFY2(s.phaseDescriptions[6].startsWith("level 4 model"), qPrintable(s.phaseDescriptions[6]));
        QVERIFY2(s.phaseDescriptions[7].startsWith("level 4"), qPrintable(s.phaseDescriptions[7]));
        QVERIFY2(s.phaseDescriptions[5].startsWith("level 3") && s.phaseDescriptions[5].contains("through the velocity level 2 gives it"),
                 qPrintable(s.phaseDescriptions[5]));
        QVERIFY2(s.phaseDescriptions[3].contains("through the pole angle level 1 holds"), qPrintable(s.phaseDescriptions[3]));
        QStringList shown;
        for (const QLabel* l : w.phaseStepper()->findChildren<QLabel*>())
            shown << l->text();
        QVERIFY2(shown.join(" ").contains("Phase VIII"), qPrintable(shown.join(" | ")));
        for (const char* key : {"hierarchy.periods[2]", "levels[3].gamma", "levels[3].noise", "levels[2].gamma"})
            QVERIFY2(w.parameters()->keys().contains(key), key);
        QStringList groups;
        for (const QGroupBox* g : w.parameters()->findChildren<QGroupBox*>())
            groups << g->title();
        QVERIFY2(groups.contains("Top level (level 4)") && groups.contains("Level 3") && groups.contains("Level 2")
                     && groups.contains("Low level (level 1)"),
                 qPrintable(groups.join(" | ")));
        QCOMPARE(w.parameters()->editor("levels[3].gamma")->text(), QString("0.8"));
        QSignalSpy applied(&w, &MainWindow::parameterApplied);
        QVERIFY(w.parameters()->enter("levels[3].gamma", "0.7"));
        QTRY_VERIFY_WITH_TIMEOUT(applied.count() == 1, 5000);
        QVERIFY(w.commandLine().contains("--set 'levels[3].gamma=0.7'"));
        QVERIFY(w.showPanel("inspector"));
        NetworkInspector* n = w.inspector();
        n->setSelection(4, "critic");
        QMetaObject::invokeMethod(w.worker(), "start");
        QTRY_VERIFY_WITH_TIMEOUT(n->currentView().available && n->currentView().level == 4, 5000);
        QCOMPARE(n->currentView().levels, 4);
        auto* level = n->findChild<QComboBox*>("inspectorLevel");
        QVERIFY(level && level->count() == hbac::kMaxLevels);
        QVERIFY(level->itemText(3) == "Level 4" && level->itemText(4).contains("not in this run"));
        QMetaObject::invokeMethod(w.worker(), "pause");
    }

    void responseDiversityIsPlotted()
    {
        // A plan of two components: each trial's response diversity is drawn on the δ_i plot
        // against its right axis, [0, 1], as the engine recorded it; one component draws none.
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("ri-two-plans.json"), 7));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.plans == 2 && !s.phases.empty(); }));
        QVERIFY(w.plots()->diversityGraph());
        QVERIFY(w.plots()->deltaPlot()->yAxis2->visible());
        // Its weight is in the Parameters dock and applies live.
        QVERIFY(w.parameters()->keys().contains("ri.diversity"));
        QSignalSpy applied(&w, &MainWindow::parameterApplied);
        QVERIFY(w.parameters()->enter("ri.diversity", "3"));
        QTRY_VERIFY_WITH_TIMEOUT(applied.count() > 0, 5000);
        QCOMPARE(applied.last().at(0).toString(), QString("ri.diversity"));
        QCOMPARE(applied.last().at(1).toBool(), true); // live
        QString value;
        QMetaObject::invokeMethod(w.worker(), "engineParameter", Qt::BlockingQueuedConnection,
                                  Q_RETURN_ARG(QString, value), Q_ARG(QString, "ri.diversity"));
        QCOMPARE(value.toDouble(), 3.0);
        QVERIFY(!w.parameters()->enter("ri.diversity", "-1")); // refused, naming the problem
        QVERIFY(!w.parameters()->error("ri.diversity").isEmpty());
        QVERIFY(w.parameters()->enter("ri.diversity", "10"));
        w.setSpeedText("max");
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials > 1800; })); // past phase II
        QMetaObject::invokeMethod(w.worker(), "pause");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.running; }));
        QCPGraph* g = w.plots()->diversityGraph();
        QVERIFY(g->dataCount() > 1800);
        bool someResponse = false;
        for (auto it = g->data()->constBegin(); it != g->data()->constEnd(); ++it) {
            QVERIFY(it->value >= 0.0 && it->value <= 1.0);
            someResponse = someResponse || it->value > 0.0;
        }
        QVERIFY(someResponse);
        QVERIFY(g->valueAxis() == w.plots()->deltaPlot()->yAxis2);
        QVERIFY(w.plots()->deltaPlot()->legend->hasItemWithPlottable(g));
        QVERIFY(w.openPreset(preset("ri-indirect.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.plans == 1; }));
        QTRY_VERIFY_WITH_TIMEOUT(!w.plots()->diversityGraph(), 5000);
        QVERIFY(!w.plots()->deltaPlot()->yAxis2->visible());
        QVERIFY(!w.parameters()->keys().contains("ri.diversity"));
    }

    void plotsReceivePoints()
    {
        MainWindow w;
        QVERIFY(w.openPreset(preset("ri-indirect.json"), 5));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QMetaObject::invokeMethod(w.worker(), "advancePhase"); // to phase II, where deltas exist
        w.setSpeedText("max");
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials > 100; }));
        QMetaObject::invokeMethod(w.worker(), "pause");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.running; }));
        QVERIFY(w.plots()->trialPoints() > 100);
        QCOMPARE(w.plots()->trialPoints(), w.lastSnapshot().trials);
        QVERIFY(w.plots()->deltaPlot()->graph(0)->dataCount() > 50);
        QVERIFY(w.plots()->valuePlot()->graph(0)->dataCount() > 10);
        QVERIFY(w.plots()->anglePlot()->graph(0)->dataCount() > 10);
        QVERIFY(w.plots()->stepsPlot()->graph(1)->dataCount() >= 2); // 50-trial bins
    }

    void badPresetKeepsTheCurrentRun()
    {
        MainWindow w;
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QTemporaryDir dir;
        QFile f(dir.filePath("bad.json"));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(R"({"plant": {"servo_rate_hz": -5}})");
        f.close();
        QSignalSpy rejected(&w, &MainWindow::presetRejected);
        QVERIFY(!w.openPreset(f.fileName()));
        QCOMPARE(rejected.count(), 1);
        QVERIFY(rejected.first().at(0).toString().contains("plant.servo_rate_hz"));
        QVERIFY(w.presetPath().endsWith("table1-case2-indirect-25hz.json"));
    }

    void closingWhileTrainingStopsTheWorker()
    {
        auto* w = new MainWindow;
        w->setQuestions(nullptr);
        QVERIFY(w->openPreset(preset("table1-case4-direct-50hz.json"), 1));
        w->setSpeedText("max");
        w->show();
        QMetaObject::invokeMethod(w->worker(), "start");
        QVERIFY(waitFor(*w, [](const Snapshot& s) { return s.running && s.totalSteps > 2000; }));
        QPointer<TrainingWorker> worker = w->worker();
        QVERIFY(w->close());
        delete w;
        QTRY_VERIFY(worker.isNull()); // deleted with its thread
    }

    // Without a test's answers the window asks with its own dialog: Reset over unsaved training
    // shows the question (naming the trial), and Cancel keeps the run.
    void theWindowAsksWithADialog()
    {
        MainWindow w;
        QVERIFY(w.questions() != nullptr);
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QMetaObject::invokeMethod(w.worker(), "stepTrial");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials == 1; }));
        QVERIFY(w.hasUnsavedTraining());
        QString asked;
        QTimer answer; // runs inside the dialog's own event loop
        answer.setInterval(20);
        connect(&answer, &QTimer::timeout, [&] {
            for (QWidget* top : QApplication::topLevelWidgets()) {
                auto* box = qobject_cast<QMessageBox*>(top);
                if (box && box->isVisible() && box->button(QMessageBox::Cancel)) {
                    asked = box->text();
                    box->button(QMessageBox::Cancel)->click();
                    answer.stop();
                }
            }
        });
        answer.start();
        w.findChild<QAction*>("reset")->trigger();
        QVERIFY2(asked.contains("unsaved training") && asked.contains("trial"), qPrintable(asked));
        drain(w);
        QCOMPARE(w.lastSnapshot().trials, 1); // not reset
        w.setQuestions(nullptr);
    }

    void unsavedTrainingAsksBeforeReset()
    {
        MainWindow w;
        int asked = 0;
        answers(w).unsaved = [&asked](const QString&) {
            ++asked;
            return MainWindow::UnsavedAnswer::Cancel; // the user says no
        };
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QVERIFY(!w.hasUnsavedTraining());
        QMetaObject::invokeMethod(w.worker(), "stepTrial");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials == 1; }));
        QVERIFY(w.hasUnsavedTraining());
        w.findChild<QAction*>("reset")->trigger();
        QCOMPARE(asked, 1);
        drain(w);
        QCOMPARE(w.lastSnapshot().trials, 1); // not reset
        QTemporaryDir dir;
        QSignalSpy saved(&w, &MainWindow::agentSaved);
        w.saveAgent(dir.filePath("agent.json"));
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 5000);
        QVERIFY(saved.first().at(1).toString().isEmpty());
        QVERIFY(!w.hasUnsavedTraining());
        QVERIFY(w.close()); // nothing unsaved: no question
        QCOMPARE(asked, 1);
    }

    // The Phases dock and Save agent say which success criterion the run uses, and whether it
    // has been met.
    void saveAgentAndPhasesSayTheSuccessCriterion_data()
    {
        QTest::addColumn<QString>("criterion");
        QTest::newRow("trial") << "trial";
        QTest::newRow("policy") << "policy";
    }

    void saveAgentAndPhasesSayTheSuccessCriterion()
    {
        QFETCH(QString, criterion);
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 1, false, {"experiment.success=" + criterion}));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        const QString said = "experiment.success = " + criterion;
        auto phasesText = [&w] {
            QString all;
            for (const QLabel* l : w.findChild<PhaseStepper*>()->findChildren<QLabel*>())
                all += l->text();
            return all;
        };
        QTRY_VERIFY2(phasesText().contains(said), qPrintable(phasesText()));
        QVERIFY(w.successCriterionText().startsWith("success = " + criterion + ":"));
        QVERIFY(w.successCriterionText().endsWith("(not met yet)"));
        // Trained to success (case 3, seed 1, succeeds under either criterion), then saved.
        w.setSpeedText("max");
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.finished; }, 120000));
        QVERIFY(w.lastSnapshot().success);
        QVERIFY(w.successCriterionText().endsWith("(met)"));
        QTemporaryDir dir;
        QSignalSpy saved(&w, &MainWindow::agentSaved);
        w.saveAgent(dir.filePath("agent.json"));
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 5000);
        const QString message = w.statusBar()->currentMessage();
        QVERIFY2(message.contains("success = " + criterion + ":") && message.endsWith("(met)"), qPrintable(message));
        QVERIFY(message.contains(criterion == "policy" ? "frozen policy balancing from 9 of 10" : "the agent may fall"));
    }

    void saveAndLoadAgentsInTheWindow()
    {
        QTemporaryDir dir;
        const QString path = dir.filePath("agent.json");
        qint64 steps = 0;
        {
            MainWindow w;
            w.setQuestions(nullptr);
            QVERIFY(w.openPreset(preset("ri-indirect.json"), 7));
            QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
            w.setSpeedText("max");
            QMetaObject::invokeMethod(w.worker(), "start");
            QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps > 30000; }));
            QMetaObject::invokeMethod(w.worker(), "pause");
            QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.running; }));
            steps = w.lastSnapshot().totalSteps;
            QSignalSpy saved(&w, &MainWindow::agentSaved);
            w.saveAgent(path);
            QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 5000);
        }
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        w.openFile(path);
        QVERIFY(waitFor(w, [steps](const Snapshot& s) { return s.totalSteps == steps && s.phases.size() == 4; }));
        QVERIFY(w.plots()->trialPoints() > 0); // the metric history came back
        QCOMPARE(w.plots()->trialPoints(), w.lastSnapshot().trials);
        // A broken agent file leaves the loaded agent in place.
        QFile bad(dir.filePath("bad.json"));
        QVERIFY(bad.open(QIODevice::WriteOnly));
        bad.write(R"({"format": "hbac-agent", "format_version": 1, "seed": 1, "config": {}})");
        bad.close();
        QSignalSpy rejected(&w, &MainWindow::agentRejected);
        w.openFile(bad.fileName());
        QTRY_VERIFY_WITH_TIMEOUT(rejected.count() == 1, 5000);
        QVERIFY(rejected.first().at(0).toString().contains("engine"));
        drain(w);
        QCOMPARE(w.lastSnapshot().totalSteps, steps);
    }

    // An agent that does not load, opened by hand: a dialog naming the problem, and the run that
    // was there goes on, named as before. One that loads takes the window's name.
    // Export for print at a journal column: 85 x 60 mm at 300 dpi with 8 pt text. The PNG has
    // that many pixels and text at least 8 pt high at 300 dpi; the PDF page and the SVG are that
    // size in points with 8 pt text; the plots on screen look as before.
    void exportForPrintHasThePrintSize()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QMetaObject::invokeMethod(w.worker(), "stepTrial");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials >= 1; }));
        const QFont screenFont = w.plots()->stepsPlot()->xAxis->tickLabelFont();
        QTemporaryDir dir;
        TrainingPlots::PrintSize size; // the journal column
        QCOMPARE(size.widthMm, 85.0);
        const QStringList files = w.exportForPrint(dir.path(), size);
        QVERIFY(files.contains(dir.filePath("response-induction-delta-i-fig-5.pdf"))); // δ kept as "delta"
        QImage png(dir.filePath("steps-per-trial.png"));
        QVERIFY(!png.isNull());
        QVERIFY2(std::abs(png.width() - 85.0 / 25.4 * 300.0) <= 1.5 && std::abs(png.height() - 60.0 / 25.4 * 300.0) <= 1.5,
                 qPrintable(QString("%1x%2").arg(png.width()).arg(png.height())));
        QVERIFY(std::abs(png.dotsPerMeterX() * 0.0254 - 300.0) < 1.0);
        // The title is the first row of text: its ink is at least the cap height of 8 pt at 300 dpi.
        int first = -1, last = -1;
        for (int y = 0; y < png.height() / 3; ++y) {
            bool ink = false;
            for (int x = 0; x < png.width() && !ink; ++x)
                ink = qGray(png.pixel(x, y)) < 110;
            if (ink && first < 0)
                first = y;
            if (!ink && first >= 0) {
                last = y;
                break;
            }
        }
        const double em = 8.0 * 300.0 / 72.0; // 8 pt in pixels at 300 dpi
        QVERIFY2(first >= 0 && last - first >= 0.6 * em, qPrintable(QString("title ink %1 px high").arg(last - first)));
        // PDF: a page of 85 x 60 mm in points; SVG: that size, text of 8 units (points) or more.
        QFile pdf(dir.filePath("steps-per-trial.pdf"));
        QVERIFY(pdf.open(QIODevice::ReadOnly));
        const QByteArray pdfBytes = pdf.readAll();
        const QSize pt = size.points();
        QCOMPARE(pt, QSize(241, 170));
        const QRegularExpressionMatch box
            = QRegularExpression("/MediaBox \\[\\s*0\\s+0\\s+([0-9.]+)\\s+([0-9.]+)\\s*\\]").match(QString::fromLatin1(pdfBytes));
        QVERIFY2(box.hasMatch() && std::abs(box.captured(1).toDouble() - pt.width()) < 1.0
                     && std::abs(box.captured(2).toDouble() - pt.height()) < 1.0,
                 qPrintable("MediaBox " + box.captured(0)));
        QFile svgFile(dir.filePath("steps-per-trial.svg"));
        QVERIFY(svgFile.open(QIODevice::ReadOnly));
        const QString svg = QString::fromUtf8(svgFile.readAll());
        const QRegularExpressionMatch width = QRegularExpression("width=\"([0-9.]+)mm\"").match(svg);
        QVERIFY2(width.hasMatch() && std::abs(width.captured(1).toDouble() - 85.0) < 0.5, qPrintable(width.captured(0)));
        int sizes = 0;
        for (const QRegularExpressionMatch& m : QRegularExpression("font-size=\"([0-9.]+)(pt|px)?\"").globalMatch(svg)) {
            QVERIFY2(m.captured(1).toDouble() >= 8.0, qPrintable(m.captured(0)));
            ++sizes;
        }
        QVERIFY(sizes > 0);
        // The plot on screen is as it was.
        QCOMPARE(w.plots()->stepsPlot()->xAxis->tickLabelFont(), screenFont);
        // Out of range: refused with the reason, nothing written.
        QTemporaryDir none;
        TrainingPlots::PrintSize tiny;
        tiny.fontPt = 1;
        QVERIFY(w.exportForPrint(none.filePath("out"), tiny).isEmpty());
        QVERIFY(w.statusBar()->currentMessage().contains("4-72 pt"));
    }

    // The status bar always says what the run does; Start is disabled, with the reason, on a
    // finished run, and a reset clears it all.
    void runStateSaysWhatTheRunDoes()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        auto* state = w.findChild<QLabel*>("runState");
        QVERIFY(state);
        QAction* start = w.findChild<QAction*>("start");
        QVERIFY(start);
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 1, false, {"experiment.max_trials=3"}));
        QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("Paused (not started)"), 5000);
        QVERIFY(start->isEnabled());
        w.setSpeedText("max");
        start->trigger();
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.finished; }, 60000));
        QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("Finished: no success, trial limit reached (3 trials)"), 5000);
        QVERIFY(!start->isEnabled());
        QVERIFY(start->toolTip().contains("Reset"));
        w.findChild<QAction*>("reset")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("Paused (not started)"), 5000);
        QVERIFY(start->isEnabled());
        QVERIFY(!w.statusBar()->currentMessage().contains("Finished"));
        // A run to success says so.
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 1));
        QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("Paused (not started)") && start->isEnabled(), 5000);
        start->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("Running") || w.lastSnapshot().finished, 5000);
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.finished; }, 60000));
        QVERIFY(w.lastSnapshot().success);
        QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("Finished: success"), 5000);
        QVERIFY(!start->isEnabled());
    }

    // The window's outputs never destroy the file the run was opened from: an agent or the
    // event log over the preset is refused and the preset kept; an agent over its own agent
    // file is the resume in place.
    void outputsNeverOverwriteTheOpenedFile()
    {
        QTemporaryDir dir;
        const QString p = dir.filePath("mine.json");
        QVERIFY(QFile::copy(preset("table1-case4-direct-50hz.json"), p));
        QFile f(p);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QByteArray original = f.readAll();
        f.close();
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(p, 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QSignalSpy saved(&w, &MainWindow::agentSaved);
        w.saveAgent(dir.path() + "/./mine.json");
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 5000);
        QVERIFY2(saved.at(0).at(1).toString().contains("is the preset this run was opened from"),
                 qPrintable(saved.at(0).at(1).toString()));
        QString error;
        QVERIFY(!w.exportEvents(p, &error));
        QVERIFY2(error.contains("preset"), qPrintable(error));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readAll(), original);
        f.close();
        // An agent file: saved over itself, as documented.
        const QString agent = dir.filePath("agent.json");
        w.saveAgent(agent);
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 2, 5000);
        QVERIFY(saved.at(1).at(1).toString().isEmpty());
        QSignalSpy loaded(w.worker(), &TrainingWorker::loaded);
        w.openFile(agent);
        QTRY_VERIFY_WITH_TIMEOUT(loaded.count() == 1, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(w.presetPath() == agent, 5000);
        w.saveAgent(agent);
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 3, 5000);
        QVERIFY2(saved.at(2).at(1).toString().isEmpty(), qPrintable(saved.at(2).at(1).toString()));
        QVERIFY(!w.exportEvents(agent, &error));
        QVERIFY2(error.contains("agent file"), qPrintable(error));
    }

    // A run that diverges stops, says what went non-finite and where, shows the last finite
    // state, and its agent is refused with the file left as it was.
    void divergedRunStopsAndSaysSo()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        auto* state = w.findChild<QLabel*>("runState");
        QVERIFY(state);
        QVERIFY(w.openPreset(preset("table1-case4-direct-50hz.json"), 1, false, {"bac.action.learning_rate=0.3"}));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QTemporaryDir dir;
        const QString path = dir.filePath("agent.json");
        QFile old(path);
        QVERIFY(old.open(QIODevice::WriteOnly));
        old.write("kept");
        old.close();
        w.setSpeedText("max");
        w.findChild<QAction*>("start")->trigger();
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.finished; }, 60000));
        const Snapshot s = w.lastSnapshot();
        QCOMPARE(s.endedBy, QStringLiteral("diverged"));
        QVERIFY2(s.divergence.startsWith("critic output not finite at step "), qPrintable(s.divergence));
        QVERIFY(!s.running);
        QVERIFY(std::isfinite(s.state.x) && std::isfinite(s.state.theta));
        QTRY_VERIFY_WITH_TIMEOUT(state->text().contains("Diverged: critic output not finite at step"), 5000);
        QVERIFY(w.statusBar()->currentMessage().contains("diverged run's agent cannot be saved"));
        QSignalSpy saved(&w, &MainWindow::agentSaved);
        w.saveAgent(path);
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 5000);
        QVERIFY2(saved.at(0).at(1).toString().contains("diverged"), qPrintable(saved.at(0).at(1).toString()));
        QVERIFY(old.open(QIODevice::ReadOnly));
        QCOMPARE(old.readAll(), QByteArray("kept"));
    }

    // Plots a run cannot fill are not shown: one level has no δ_i and no plan, a hierarchy
    // without induction no δ_i.
    void plotsWithoutDataAreHidden()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        w.show();
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty() && s.plans == 0; }));
        QTRY_VERIFY_WITH_TIMEOUT(!w.plots()->deltaPlot()->isVisible(), 5000);
        QCOMPARE(w.plots()->anglePlot()->legend->itemCount(), 1); // θ only
        // A two-level run shows δ_i with induction only (RI, not Table 2); its legend lists a
        // plan's series once it has a curve: the explicit role's angle and Y_1 on Table 2, only
        // Y_1 on RI (its plan asks for no angle).
        auto legendNames = [&w] {
            QStringList names;
            QCPLegend* legend = w.plots()->anglePlot()->legend;
            for (int i = 0; i < legend->itemCount(); ++i)
                if (auto* item = qobject_cast<QCPPlottableLegendItem*>(legend->item(i)))
                    names << item->plottable()->name();
            return names;
        };
        for (const char* name : {"table2-indirect-erl.json", "ri-indirect.json"}) {
            QVERIFY(w.openPreset(preset(name), 1));
            QVERIFY(waitFor(w, [](const Snapshot& s) { return s.plans == 1; }));
            const bool induction = QString(name).startsWith("ri-");
            QTRY_COMPARE_WITH_TIMEOUT(w.plots()->deltaPlot()->isVisible(), induction, 5000);
            QTRY_COMPARE_WITH_TIMEOUT(legendNames(), QStringList{"θ"}, 5000); // nothing to draw yet
            QMetaObject::invokeMethod(w.worker(), "advancePhase"); // phase II: the plan at work
            QMetaObject::invokeMethod(w.worker(), "start");
            QVERIFY(waitFor(w, [](const Snapshot& s) { return s.t.size() > 10 && s.phaseIndex > 0; }, 30000));
            QMetaObject::invokeMethod(w.worker(), "pause");
            const QStringList expected = QString(name).startsWith("ri")
                                             ? QStringList{"θ", "plan Y₁"}
                                             : QStringList{"θ", "θ planned", "plan Y₁"};
            QTRY_COMPARE_WITH_TIMEOUT(legendNames(), expected, 5000);
            // Where phase II began is marked on steps per trial.
            QTRY_COMPARE_WITH_TIMEOUT(w.plots()->phaseLabels(), QStringList{"phase II"}, 5000);
        }
    }

    // Run → Copy as command line: the hbac-cli line, run, gives the window's run, edits included.
    void copiedCommandLineReproducesTheRun()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 4));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QTRY_VERIFY_WITH_TIMEOUT(w.parameters()->editor("bac.noise") != nullptr, 5000);
        QSignalSpy applied(&w, &MainWindow::parameterApplied);
        QVERIFY(w.parameters()->enter("bac.noise", "0.15"));
        QVERIFY(w.parameters()->enter("bac.critic.learning_rate", "0.025"));
        QTRY_VERIFY_WITH_TIMEOUT(applied.count() == 2, 5000);
        w.findChild<QAction*>("copyCommandLine")->trigger();
        const QString line = QGuiApplication::clipboard()->text();
        QCOMPARE(line, QString("hbac-cli train --preset %1 --seed 4 --set 'levels[0].noise=0.15' --set 'levels[0].critic.learning_rate=0.025'")
                           .arg(preset("table1-case3-indirect-17hz.json")));
        w.setSpeedText("max");
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.finished; }, 120000));
        QStringList args = shellWords(line);
        QCOMPARE(args.takeFirst(), QString("hbac-cli"));
        QProcess cli;
        cli.start(QStringLiteral(HBAC_CLI), args);
        QVERIFY(cli.waitForFinished(120000));
        QCOMPARE(cli.exitCode(), 0);
        const nlohmann::json r = nlohmann::json::parse(cli.readAllStandardOutput().toStdString());
        QCOMPARE(r["success"].get<bool>(), w.lastSnapshot().success);
        QCOMPARE(r["trials"].get<int>(), w.lastSnapshot().trials);
        QCOMPARE(r["steps"].get<qint64>(), w.lastSnapshot().totalSteps);
        // An edit while the run goes on is named, with its step, after the line.
        w.findChild<QAction*>("reset")->trigger();
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps == 0; }));
        QMetaObject::invokeMethod(w.worker(), "stepTrial");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials >= 1; }));
        QVERIFY(w.parameters()->enter("bac.gamma", "0.9"));
        QTRY_VERIFY_WITH_TIMEOUT(applied.count() == 3, 5000);
        QVERIFY2(w.commandLine().contains("--set 'levels[0].gamma=0.9'  # edited during the run"), qPrintable(w.commandLine()));
        QVERIFY(w.commandLine().contains(QRegularExpression("levels\\[0\\]\\.gamma=0.9 at plant step [1-9]")));
    }

    // Save agent suggests <preset>-seed<N>-trial<T>.json in the folder last used, T the trial the
    // view shows (the one under way: trial 2, step 0 after one trial), and says which trial it saved.
    void saveAgentSuggestsANameAndSaysTheTrial()
    {
        QTemporaryDir dir;
        QSettings().setValue("files/last", dir.path());
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 4));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QMetaObject::invokeMethod(w.worker(), "stepTrial");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials == 1; }));
        QCOMPARE(w.view()->frame().trial, 2);
        QCOMPARE(w.suggestedAgentPath(), dir.filePath("table1-case3-indirect-17hz-seed4-trial2.json"));
        QSignalSpy saved(&w, &MainWindow::agentSaved);
        w.saveAgent(w.suggestedAgentPath());
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 5000);
        QVERIFY2(w.statusBar()->currentMessage().contains("at trial 2, step "), qPrintable(w.statusBar()->currentMessage()));
        QSettings().remove("files/last");
        QCOMPARE(w.suggestedAgentPath(), QString("table1-case3-indirect-17hz-seed4-trial2.json"));
    }

    // While a grid sweep runs its heatmap fills in cell by cell; a sweep cancelled then is kept in
    // the history as cancelled, with the cells that finished.
    void heatmapFillsInAsCellsFinish()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case1-indirect-50hz.json"), 1));
        ExperimentsPanel* e = w.experiments();
        QSignalSpy done(e, &ExperimentsPanel::finished);
        // The first cell (two trials a run) ends at once, the second (3,000) takes a while.
        QVERIFY(e->runSweep(1, 20, "experiment.max_trials=2,3000"));
        SweepHeatmap* h = e->heatmap();
        QTRY_VERIFY_WITH_TIMEOUT(h->hasGrid() && h->cellTexts().value(0) == "0/20", 30000);
        QVERIFY(e->running());
        QVERIFY2(h->cellTexts().value(1).endsWith("…"), qPrintable(h->cellTexts().join(" | ")));
        auto* map = qobject_cast<QCPColorMap*>(h->successPlot()->plottable(0));
        QCOMPARE(map->data()->cell(0, 0), 0.0);        // a finished cell has its colour
        QVERIFY(std::isnan(map->data()->cell(1, 0)));  // a running one none yet
        e->cancel();
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 30000);
        QVERIFY(done.first().at(0).toBool());
        QCOMPARE(e->historyCount(), 1);
        QVERIFY2(e->historyTitle(0).contains("(cancelled)"), qPrintable(e->historyTitle(0)));
        QCOMPARE(e->results().at(0)["cells"][0]["experiments"].get<int>(), 20);
        QVERIFY(e->results().at(0)["cells"][1]["experiments"].get<int>() < 20);
        e->showHistory(0);
        QCOMPARE(h->cellTexts().value(0), QString("0/20"));
        // The cell the cancel cut short says so (or "not run" when none of its seeds ran).
        const auto& cut = e->results().at(0)["cells"][1];
        const int ran = cut["experiments"].get<int>();
        QCOMPARE(h->cellTexts().value(1), ran == 0 ? QString("not run")
                                                   : QString("%1/%2 (cancelled)").arg(cut["successes"].get<int>()).arg(ran));
    }

    // A new run shows nothing of the old one: after a reset, an open and a load the force and
    // its arrow are 0 until the new run pushes.
    void aNewRunClearsTheForce()
    {
        QTemporaryDir dir;
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case6-direct-17hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        const auto pushed = [&w] {
            const qint64 from = w.lastSnapshot().totalSteps;
            QMetaObject::invokeMethod(w.worker(), "stepOnce");
            return waitFor(w, [from](const Snapshot& s) { return s.totalSteps > from && s.force != 0.0; })
                && w.view()->frame().force != 0.0;
        };
        QVERIFY(pushed());
        QString saved = dir.filePath("a.json");
        w.saveAgent(saved);
        QTRY_VERIFY(QFileInfo::exists(saved));
        quint64 generation0 = w.lastSnapshot().generation;
        QMetaObject::invokeMethod(w.worker(), "reset");
        QVERIFY(waitFor(w, [generation0](const Snapshot& s) { return s.generation != generation0; }));
        QCOMPARE(w.lastSnapshot().force, 0.0);
        QCOMPARE(w.view()->frame().force, 0.0);
        QVERIFY(pushed());
        generation0 = w.lastSnapshot().generation;
        QVERIFY(w.openPreset(preset("table1-case5-direct-25hz.json"), 1));
        QVERIFY(waitFor(w, [generation0](const Snapshot& s) { return s.generation != generation0; }));
        QCOMPARE(w.view()->frame().force, 0.0);
        QVERIFY(pushed());
        const quint64 generation = w.lastSnapshot().generation;
        w.openAgent(saved);
        QVERIFY(waitFor(w, [generation](const Snapshot& s) { return s.generation != generation; }));
        QCOMPARE(w.lastSnapshot().totalSteps, qint64(1));
        QCOMPARE(w.view()->frame().force, 0.0);
    }

    // The Parameters dock shows what the preset uses: Response Induction's k1, k2 and gain only
    // where it induces (not on Lesson 3's explicit role).
    void parametersShowWhatThePresetUses()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("lessons/3-two-level-phases.json"), 1));
        QTRY_VERIFY_WITH_TIMEOUT(w.parameters()->editor("hierarchy.period") != nullptr, 5000);
        for (const char* key : {"ri.k1", "ri.k2", "ri.gain"})
            QVERIFY2(!w.parameters()->editor(key), key);
        QVERIFY(w.openPreset(preset("lessons/4-response-induction.json"), 1));
        QTRY_VERIFY_WITH_TIMEOUT(w.parameters()->editor("ri.gain") != nullptr, 5000);
        QVERIFY(w.parameters()->editor("ri.k1") && w.parameters()->editor("ri.k2"));
    }

    // A lesson starts in real time (1×) whatever speed the last run had; a preset keeps it.
    void aLessonStartsAtOneTimes()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        auto* speed = w.findChild<QComboBox*>("speed");
        QVERIFY(speed);
        const QString oneTimes = speed->currentText();
        QVERIFY(w.openPreset(preset("table2-indirect-erl.json"), 1));
        w.setSpeedText("max");
        QCOMPARE(speed->currentIndex(), speed->count() - 1);
        QVERIFY(w.openPreset(preset("table1-case1-indirect-50hz.json"), 1));
        QCOMPARE(speed->currentIndex(), speed->count() - 1);
        QVERIFY(w.openPreset(preset("lessons/6-three-level-cascade.json"), 1));
        QCOMPARE(speed->currentText(), oneTimes);
    }

    // The table's spread: "—" for no success, "mean ± —" for one (a single value has none).
    void aSingleSuccessHasNoSpread()
    {
        const auto cell = [](int successes, nlohmann::json mean, nlohmann::json sd) {
            return nlohmann::json{{"experiments", 3}, {"successes", successes}, {"successes_ci95", {0.0, 1.0}},
                                  {"mean_trials_to_success", mean}, {"sd_trials_to_success", sd},
                                  {"median_trials_to_success", mean}, {"mean_steps_to_success", mean},
                                  {"sd_steps_to_success", sd}, {"median_steps_to_success", mean}};
        };
        SweepTableModel model;
        SweepTableModel::Source source;
        source.experiment = "x";
        for (const auto& c : {cell(0, nullptr, nullptr), cell(1, 12.0, nullptr), cell(2, 12.0, 3.0)})
            model.add(source, hbac::sweepReport(c));
        const int n = static_cast<int>(SweepTableModel::columns().indexOf("N_ave ± sd"));
        QCOMPARE(model.text(0, n), QString("—"));
        QCOMPARE(model.text(1, n), QString("12 ± —"));
        QCOMPARE(model.text(2, n), QString("12 ± 3"));
    }

    // Two sweeps of the history side by side, each table as it was; the sweep's command line,
    // run, gives the sweep's results.
    void sweepsCompareAndCopyAsACommandLine()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case6-direct-17hz.json"), 1));
        ExperimentsPanel* e = w.experiments();
        QSignalSpy done(e, &ExperimentsPanel::finished);
        QTRY_VERIFY_WITH_TIMEOUT(w.parameters()->editor("bac.critic.learning_rate"), 5000);
        QVERIFY(w.parameters()->enter("bac.critic.learning_rate", "0.025"));
        QTRY_COMPARE_WITH_TIMEOUT(e->findChild<QLineEdit*>("overrides")->text(), QString("levels[0].critic.learning_rate=0.025"), 5000);
        e->controlsBox()->setChecked(true);
        QVERIFY(e->runSweep(1, 3, "levels[0].noise=0.1,0.2"));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 60000);
        const QString first = e->tableCsv();
        e->copyCommandLine();
        const QString line = QGuiApplication::clipboard()->text();
        QVERIFY(w.events().last().contains(line)); // and in the event log
        QCOMPARE(line, QString("hbac-cli sweep --preset %1 --seeds 1-3 --set 'levels[0].critic.learning_rate=0.025' "
                               "--grid 'levels[0].noise=0.1,0.2' --control top --curves")
                           .arg(preset("table1-case6-direct-17hz.json")));
        QStringList args = shellWords(line);
        QCOMPARE(args.takeFirst(), QString("hbac-cli"));
        QProcess cli;
        cli.start(QStringLiteral(HBAC_CLI), args << "--jobs" << "2");
        QVERIFY(cli.waitForFinished(120000));
        QCOMPARE(cli.exitCode(), 0);
        nlohmann::json fromCli = nlohmann::json::parse(cli.readAllStandardOutput().toStdString());
        nlohmann::json fromPanel = e->results().at(0);
        QCOMPARE(fromCli["cells"].dump(), fromPanel["cells"].dump());

        e->controlsBox()->setChecked(false);
        QVERIFY(e->runSweep(4, 5));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 2, 60000);
        const QString second = e->tableCsv();
        auto* compare = e->findChild<QPushButton*>("compareSweep");
        QVERIFY(compare && compare->isEnabled());
        QWidget* side = e->compareHistory(0, 1);
        QVERIFY(side && side->isVisible());
        auto* left = side->findChild<SweepTableModel*>("compareLeft");
        auto* right = side->findChild<SweepTableModel*>("compareRight");
        QVERIFY(left && right);
        auto csvOf = [](SweepTableModel* t) {
            QStringList rows;
            for (int r = 0; r < t->rowCount(); ++r) {
                QStringList row;
                for (int c = 0; c < t->columnCount(); ++c)
                    row << t->text(r, c);
                rows << row.join('|');
            }
            return rows;
        };
        QCOMPARE(left->rowCount(), 2);
        QCOMPARE(right->rowCount(), 1);
        for (const QString& row : csvOf(left))
            QVERIFY2(first.contains(row.section('|', 2, 2)), qPrintable(row));
        QVERIFY(csvOf(right).value(0).contains("table1-case6-direct-17hz levels[0].critic.learning_rate=0.025|"));
        QCOMPARE(e->tableCsv(), second); // the panel's own table is untouched
        QVERIFY(!e->compareHistory(0, 5));
        side->close();
    }

    /// The window's calls to the worker: call() queues them in order and returns at once,
    /// callNow() returns with the slot's result, and after stop() nothing more runs (and callNow
    /// says so).
    void workerClientCallsInOrderThenStops()
    {
        QTemporaryDir dir;
        const QString first = dir.filePath("first.json"), late = dir.filePath("late.json");
        WorkerClient client;
        QSignalSpy loaded(client.worker(), &TrainingWorker::loaded);
        client.call(&TrainingWorker::load, hbac::loadPreset(preset("table1-case4-direct-50hz.json").toStdString()),
                    quint64(3));
        for (int i = 0; i < 25; ++i)
            client.call(&TrainingWorker::stepOnce);
        // Queued behind the load and the steps: the agent saved holds all 25.
        QCOMPARE(client.callNow(&TrainingWorker::saveAgentNow, first), std::optional<QString>(QString()));
        QCOMPARE(client.worker()->stepsDone(), qint64(25));
        QVERIFY(QFile::exists(first));
        QTRY_COMPARE_WITH_TIMEOUT(loaded.count(), 1, 5000);
        QVERIFY(!client.stopped());
        client.stop();
        QVERIFY(client.stopped());
        client.call(&TrainingWorker::saveAgent, late);
        QVERIFY(!client.callNow(&TrainingWorker::saveAgentNow, late).has_value()); // not run: no result
        QVERIFY(!client.callNow(&TrainingWorker::pause));
        QVERIFY(!QFile::exists(late));
        client.stop(); // twice is once
    }

    // An edit the engine refuses is reported with the name the form gives it, the key beside it,
    // and the value in force is shown again.
    void refusedEditNamesTheParameter()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 1));
        QTRY_VERIFY_WITH_TIMEOUT(w.parameters()->editor("bac.noise"), 5000);
        const QString before = w.parameters()->editor("bac.noise")->text();
        QSignalSpy applied(&w, &MainWindow::parameterApplied);
        w.requestParameter("bac.noise", "-3"); // past the form, as a script would
        QTRY_COMPARE_WITH_TIMEOUT(applied.count(), 1, 5000);
        QVERIFY(!applied.first().at(2).toString().isEmpty());
        const QString message = w.statusBar()->currentMessage();
        QVERIFY2(message.startsWith(ParameterPanel::label("bac.noise") + " (bac.noise) not applied: "), qPrintable(message));
        QVERIFY(ParameterPanel::label("bac.noise") != "bac.noise");
        QCOMPARE(w.parameters()->editor("bac.noise")->text(), before);
        QVERIFY(w.events().last().contains(ParameterPanel::label("bac.noise")));
    }

    // The session's sweeps are not kept: quitting a window that ran one says so, and "Keep
    // working" keeps the window open; with no sweep, or once the answer is to quit, it closes.
    void quittingSaysTheSweepsAreNotKept()
    {
        MainWindow w;
        answers(w); // an interactive window
        QList<int> asked;
        bool quit = false;
        answers(w).loseSweeps = [&](int sweeps) {
            asked << sweeps;
            return quit;
        };
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        ExperimentsPanel* e = w.experiments();
        QSignalSpy done(e, &ExperimentsPanel::finished);
        QVERIFY(e->runSweep(1, 2, "experiment.max_trials=2"));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 30000);
        QVERIFY(!w.close());
        QCOMPARE(asked, QList<int>{1});
        QVERIFY(w.isVisible());
        quit = true;
        QVERIFY(w.close());
        QCOMPARE(asked, (QList<int>{1, 1}));
        // A window that ran no sweep closes without the question.
        MainWindow plain;
        answers(plain).loseSweeps = answers(w).loseSweeps;
        plain.show();
        QVERIFY(QTest::qWaitForWindowExposed(&plain));
        QVERIFY(plain.close());
        QCOMPARE(asked.size(), 2);
    }

    // A status message never cut mid-word: too long for the room beside the run's figures, it
    // ends in "…" and the bar's tooltip holds it whole; a short one is shown as it is.
    void statusMessagesAreElidedNotCut()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        w.resize(800, 600);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.openPreset(preset("lessons/3-two-level-phases.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        const QString longer = "Agent saved to /home/someone/a/very/long/folder/of/experiments/" + QString(60, 'x') + ".json at trial 1234";
        w.showStatus(longer, 60000);
        QStatusBar* bar = w.statusBar();
        QVERIFY(bar->currentMessage().endsWith(QChar(0x2026)));
        QVERIFY(bar->fontMetrics().horizontalAdvance(bar->currentMessage()) < bar->width());
        QCOMPARE(bar->toolTip(), longer);
        w.showStatus("Saved.", 60000);
        QCOMPARE(bar->currentMessage(), QString("Saved."));
        QVERIFY(bar->toolTip().isEmpty());
    }

    // Zoom scales every text: the docks' titles (drawn in a font of their own) and the lesson's
    // title with the rest, and back at 100 %.
    void zoomScalesEveryText()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        w.setPersistView(false);
        QVERIFY(w.openPreset(preset("lessons/3-two-level-phases.json"), 1));
        auto* dock = w.findChild<QDockWidget*>("plotsDock");
        auto* title = w.findChild<QLabel*>("lessonTitle");
        QVERIFY(dock && title);
        w.setZoom(1.0);
        const double text = QApplication::font().pointSizeF();
        const double dockTitle = dock->font().pointSizeF(), lessonTitle = title->font().pointSizeF();
        w.setZoom(2.0);
        QCOMPARE(QApplication::font().pointSizeF(), 2 * text);
        QCOMPARE(dock->font().pointSizeF(), 2 * dockTitle);
        QTRY_COMPARE(title->font().pointSizeF(), 2 * lessonTitle);
        QVERIFY(dock->font() != QApplication::font("QDockWidget")); // so the dock draws its title in it
        w.setZoom(1.0);
        QCOMPARE(dock->font().pointSizeF(), dockTitle);
        QTRY_COMPARE(title->font().pointSizeF(), lessonTitle);
    }

    // Run → Roles of the state variables: the open preset's estimate, as hbac-cli roles gives it.
    void rolesDialogShowsTheEstimate()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 1));
        QTRY_VERIFY_WITH_TIMEOUT(w.parameters()->editor("bac.noise"), 5000); // loaded
        w.findChild<QAction*>("showRoles")->trigger();
        auto* d = w.findChild<RolesDialog*>("rolesDialog");
        QVERIFY(d && d->isVisible());
        QCOMPARE(d->variables()->rowCount(), 4);
        QCOMPARE(d->modes()->rowCount(), 4);
        const hbac::RoleEstimate e = hbac::estimateRoles(hbac::loadPreset(preset("table1-case3-indirect-17hz.json").toStdString()), 1);
        for (int r = 0; r < 4; ++r) {
            QCOMPARE(d->variables()->item(r, 0)->text(), QString::fromStdString(e.variables[static_cast<std::size_t>(r)].name));
            QCOMPARE(d->variables()->item(r, 2)->text(), QString(e.variables[static_cast<std::size_t>(r)].fast ? "fast" : "slow"));
        }
        QCOMPARE(d->variables()->item(2, 2)->text(), QString("fast")); // theta
        QCOMPARE(d->variables()->item(0, 2)->text(), QString("slow")); // x
        // Sized to its content: no table scrolls, every cell whole, the dialog on the screen.
        for (QTableWidget* t : {d->variables(), d->modes()}) {
            QTRY_VERIFY(t->isVisible());
            QVERIFY(!t->horizontalScrollBar()->isVisible() && !t->verticalScrollBar()->isVisible());
            QVERIFY2(t->viewport()->width() >= t->horizontalHeader()->length()
                         && t->viewport()->height() >= t->verticalHeader()->length(),
                     qPrintable(QString("%1: %2x%3 for %4x%5").arg(t->objectName()).arg(t->viewport()->width())
                                    .arg(t->viewport()->height()).arg(t->horizontalHeader()->length())
                                    .arg(t->verticalHeader()->length())));
        }
        QVERIFY(d->screen()->availableGeometry().contains(d->frameGeometry()));
        d->close();
    }

    // One trial figure everywhere: saved from the unsaved-training prompt at two phase
    // boundaries, at 20 points where the running run happens to be, and after the last trial, the view, the status
    // bar, the prompt, the suggested file name, the event log and the file itself (reopened)
    // name the same trial. The prompt pauses the run first; Cancel lets it go on.
    void oneTrialFigureEverywhere()
    {
        QTemporaryDir dir;
        MainWindow w;
        QString shownError;
        answers(w).error = [&shownError](const QString& title, const QString& message) { shownError = title + ": " + message; };
        // Short phases, and the whole run bounded (a slow machine reaches its end too).
        const QStringList quick{"bac.model.train_steps=2000", "phases.control_budget_trials=60",
                                "bac2.model.train_steps=5000", "phases.top_max_trials=2000",
                                "experiment.max_steps=5000000"};
        QVERIFY(w.openPreset(preset("table2-indirect-erl.json"), 4, false, quick));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.phases.size() == 4; }));
        w.setSpeedText("max");
        auto* status = w.findChild<QLabel*>("statusTrial");
        QVERIFY(status);
        int promptTrial = -1, saves = 0;
        MainWindow::UnsavedAnswer answer = MainWindow::UnsavedAnswer::Save;
        answers(w).unsaved = [&](const QString&) {
            promptTrial = w.lastSnapshot().trialShown();
            // The run is paused while the prompt is up.
            [&] { QVERIFY(!w.lastSnapshot().running); }();
            return answer;
        };
        QString suggested;
        answers(w).savePath = [&] {
            suggested = QFileInfo(w.suggestedAgentPath()).fileName();
            return dir.filePath(QString("agent%1.json").arg(++saves));
        };
        const auto checkSave = [&](const char* where) {
            const int before = saves;
            QVERIFY2(w.confirmDiscard("Reset"), qPrintable(QString(where) + ": " + shownError));
            QCOMPARE(saves, before + 1);
            const Snapshot& s = w.lastSnapshot();
            const int trial = s.trialShown();
            QCOMPARE(promptTrial, trial);
            QCOMPARE(w.view()->frame().trial, trial);
            QCOMPARE(status->text(), QString("trial %1").arg(trial));
            QVERIFY2(suggested.endsWith(QString("-trial%1.json").arg(trial)), qPrintable(suggested));
            const QString file = QString("agent%1.json").arg(saves);
            QTRY_VERIFY(!w.events().isEmpty() && w.events().last().contains("saved agent") && w.events().last().contains(file));
            QVERIFY2(w.events().last().contains(QString("[trial %1,").arg(trial)),
                     qPrintable(w.events().last() + QString(" / shown: trial %1, trials %2, step in trial %3, total %4, finished %5")
                                    .arg(trial).arg(s.trials).arg(s.stepInTrial).arg(s.totalSteps).arg(s.finished)));
            const auto t = hbac::loadAgent(dir.filePath(QString("agent%1.json").arg(saves)).toStdString());
            QCOMPARE(t->result().trials + (t->finished() ? 0 : 1), trial);
            QCOMPARE(static_cast<qint64>(t->result().steps), static_cast<qint64>(s.totalSteps));
        };
        // At the first two phase boundaries: trial by trial until the phase changes.
        for (int boundary = 1; boundary <= 2; ++boundary) {
            while (w.lastSnapshot().phaseIndex < boundary) {
                const int before = w.lastSnapshot().trials;
                QMetaObject::invokeMethod(w.worker(), "stepTrial");
                QVERIFY(waitFor(w, [before](const Snapshot& s) { return s.trials > before && !s.running; }));
            }
            checkSave("at a phase boundary");
        }
        // At 20 points where a running run happens to be when the prompt comes (in real time, 4×:
        // a few steps apart, inside trials).
        w.setSpeedText("4");
        for (int k = 0; k < 20 && !w.lastSnapshot().finished; ++k) {
            const qint64 from = w.lastSnapshot().totalSteps;
            QMetaObject::invokeMethod(w.worker(), "start");
            QVERIFY(waitFor(w, [from](const Snapshot& s) { return (s.running && s.totalSteps > from) || s.finished; }, 60000));
            checkSave("while running");
        }
        QCOMPARE(saves, 22);
        // Cancel: the run goes on from where it paused.
        if (!w.lastSnapshot().finished) {
            answer = MainWindow::UnsavedAnswer::Cancel;
            QMetaObject::invokeMethod(w.worker(), "start");
            QVERIFY(waitFor(w, [](const Snapshot& s) { return s.running; }));
            QVERIFY(!w.confirmDiscard("Reset"));
            QVERIFY(waitFor(w, [](const Snapshot& s) { return s.running || s.finished; }));
            answer = MainWindow::UnsavedAnswer::Save;
        }
        // After the last trial.
        w.setSpeedText("max");
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.finished; }, 300000));
        checkSave("after the last trial");
    }

    // Unsaved training before Reset: Cancel keeps the run, Save writes the agent first (a save
    // that fails keeps the run and the old file), Discard resets at once.
    void unsavedTrainingPromptSavesDiscardsOrCancels()
    {
        QTemporaryDir dir;
        MainWindow w;
        QStringList shown;
        answers(w).error = [&shown](const QString& title, const QString& message) { shown << title << message; };
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 2));
        QAction* reset = w.findChild<QAction*>("reset");
        auto train = [&w] {
            const int before = w.lastSnapshot().trials;
            QMetaObject::invokeMethod(w.worker(), "stepTrial");
            return waitFor(w, [before](const Snapshot& s) { return s.trials > before && !s.running; });
        };
        QVERIFY(train());
        const qint64 steps = w.lastSnapshot().totalSteps;
        QVERIFY(steps > 0 && w.hasUnsavedTraining());
        QStringList asked;
        MainWindow::UnsavedAnswer answer = MainWindow::UnsavedAnswer::Cancel;
        answers(w).unsaved = [&](const QString& what) {
            asked << what;
            return answer;
        };
        QString target;
        answers(w).savePath = [&target] { return target; };

        reset->trigger(); // Cancel
        drain(w);
        QCOMPARE(asked, QStringList{"Reset"});
        QCOMPARE(w.lastSnapshot().totalSteps, steps);

        answer = MainWindow::UnsavedAnswer::Save; // onto a read-only file: refused, nothing lost
        target = dir.filePath("read-only.json");
        {
            QFile f(target);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("old");
        }
        QFile::setPermissions(target, QFileDevice::ReadOwner | QFileDevice::ReadGroup);
        reset->trigger();
        drain(w);
        QCOMPARE(w.lastSnapshot().totalSteps, steps);
        QVERIFY2(shown.size() == 2 && shown[1].contains("read-only.json") && shown[1].contains("kept"), qPrintable(shown.join(" | ")));
        {
            QFile f(target);
            QVERIFY(f.open(QIODevice::ReadOnly));
            QCOMPARE(f.readAll(), QByteArray("old"));
        }

        target = dir.filePath("saved.json"); // Save, then the reset
        reset->trigger();
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps == 0; }));
        const auto saved = hbac::loadAgent(target.toStdString());
        QCOMPARE(static_cast<qint64>(saved->totalSteps()), steps);
        QCOMPARE(saved->seed(), quint64(2));

        QVERIFY(train());
        answer = MainWindow::UnsavedAnswer::Discard;
        target = dir.filePath("never.json");
        reset->trigger();
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.totalSteps == 0; }));
        QVERIFY(!QFile::exists(target));
        QCOMPARE(asked.size(), 4);
    }

    // Steps per trial follows the whole run: a right-click (and its menu, closed with Esc) does
    // not stop it; a zoom holds the view, says so and shows Follow, which brings it back; an
    // export while held is of the whole run.
    void plotsFollowTheRunUnlessHeld()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        w.resize(1280, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.openPreset(preset("table1-case6-direct-17hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        w.showPanel("plots");
        TrainingPlots* plots = w.plots();
        QCustomPlot* steps = plots->stepsPlot();
        w.setSpeedText("max");
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials >= 20; }, 60000));
        const QPoint centre = steps->axisRect()->rect().center();
        bool menuClosed = false;
        QTimer closer;
        connect(&closer, &QTimer::timeout, &closer, [&] {
            if (QWidget* menu = QApplication::activePopupWidget()) {
                QTest::keyClick(menu, Qt::Key_Escape);
                menuClosed = true;
            }
        });
        closer.start(5);
        QTest::mousePress(steps, Qt::RightButton, {}, centre);
        QTest::mouseRelease(steps, Qt::RightButton, {}, centre);
        QContextMenuEvent menuEvent(QContextMenuEvent::Mouse, centre, steps->mapToGlobal(centre));
        QApplication::sendEvent(steps, &menuEvent);
        QTRY_VERIFY(menuClosed);
        closer.stop();
        QVERIFY(plots->following());
        const int before = w.lastSnapshot().trials;
        QVERIFY(waitFor(w, [before](const Snapshot& s) { return s.trials >= before + 50 || !s.running; }, 120000));
        QMetaObject::invokeMethod(w.worker(), "pause");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.running; }));
        const int last = w.lastSnapshot().trials;
        QTRY_VERIFY2(steps->xAxis->range().upper >= last && steps->xAxis->range().lower <= 1,
                     qPrintable(QString("x from %1 to %2, last trial %3").arg(steps->xAxis->range().lower)
                                    .arg(steps->xAxis->range().upper).arg(last)));
        QVERIFY(!plots->followButton()->isVisible());

        // A zoom holds the view, and both plots of the whole run say so.
        QWheelEvent wheel(centre, steps->mapToGlobal(centre), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                          Qt::NoScrollPhase, false);
        QApplication::sendEvent(steps, &wheel);
        QVERIFY(!plots->following());
        QVERIFY(plots->followButton()->isVisible());
        QVERIFY(plots->heldNotes().front()->isVisible());
        for (QLabel* note : plots->heldNotes()) // over every plot of the whole run that shows
            QCOMPARE(note->isVisibleTo(plots), note->parentWidget()->isVisibleTo(plots));
        QVERIFY(plots->heldNotes().front()->text().contains("view held"));
        const QCPRange held = steps->xAxis->range();
        QVERIFY(held.upper < last);
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [last](const Snapshot& s) { return s.trials >= last + 10 || !s.running; }, 120000));
        QMetaObject::invokeMethod(w.worker(), "pause");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.running; }));
        QCOMPARE(steps->xAxis->range(), held);
        // An export while held is of the whole run; the view stays held.
        QTemporaryDir dir;
        QString error;
        QVERIFY2(!plots->exportAll(dir.path(), 600, 400, &error).isEmpty(), qPrintable(error));
        QCOMPARE(steps->xAxis->range(), held);
        QFile csv(dir.filePath(TrainingPlots::plotName(steps) + ".csv"));
        QVERIFY(csv.open(QIODevice::ReadOnly));
        QVERIFY(csv.readAll().count('\n') > static_cast<qsizetype>(held.upper));
        // Follow brings the whole run back.
        QTest::mouseClick(plots->followButton(), Qt::LeftButton);
        QVERIFY(plots->following());
        QVERIFY(!plots->followButton()->isVisible());
        QVERIFY(!plots->heldNotes().front()->isVisible());
        QVERIFY(steps->xAxis->range().upper >= w.lastSnapshot().trials);
    }

    // The Experiments panel opens a study's result (hbac-cli study --out) in a window of its own:
    // one panel per servo rate, a line per learner, the table beneath; its figure exports with
    // the panel's charts. What is not a study, or a doctored one, is refused by name.
    void experimentsPanelOpensAStudy()
    {
        QTemporaryDir dir;
        const QString out = dir.filePath("study.json");
        QProcess cli;
        cli.start(QStringLiteral(HBAC_CLI), {"study", "--spec", QStringLiteral(HBAC_SOURCE_DIR "/presets/studies/time-scales.json"),
                                             "--quick", "--out", out});
        QVERIFY(cli.waitForFinished(300000));
        QCOMPARE(cli.exitCode(), 0);
        MainWindow w;
        w.setQuestions(nullptr);
        ExperimentsPanel* e = w.experiments();
        QVERIFY(!e->studyWindow()->isVisible());
        QString error;
        QVERIFY2(e->openStudy(out, &error), qPrintable(error));
        QVERIFY(e->studyWindow()->isVisible());
        QVERIFY(e->studyWindow()->windowTitle().contains("study.json"));
        QCOMPARE(e->studyChart()->panelTitles(), QStringList({"plant.servo_rate_hz = 17", "plant.servo_rate_hz = 200"}));
        QCOMPARE(e->studyChart()->learners().size(), 6);
        QCOMPARE(e->studyChart()->learners().front(), QString("flat"));
        // Two panels of two rows, a success line and a steps line per learner in each.
        QCOMPARE(e->studyChart()->plot()->graphCount(), 2 * 2 * 6);
        QVERIFY2(e->studyTable().contains(QString::fromUtf8("τ_slow/τ_fast")), qPrintable(e->studyTable()));
        const QStringList files = e->exportAll(dir.filePath("export"), &error);
        QVERIFY2(files.contains(dir.filePath("export/study.png")), qPrintable(files.join(' ') + error));

        QFile doctored(dir.filePath("doctored.json")), source(out);
        QVERIFY(source.open(QIODevice::ReadOnly) && doctored.open(QIODevice::WriteOnly));
        doctored.write(source.readAll().replace("\"successes\": 0", "\"successes\": 1"));
        doctored.close();
        QVERIFY(!e->openStudy(doctored.fileName(), &error));
        QVERIFY2(error.contains("doctored.json: its summary ('cells') is not what its runs give"), qPrintable(error));
        QVERIFY(!e->openStudy(preset("table2-indirect-erl.json"), &error));
        QVERIFY2(error.contains("table2-indirect-erl.json is not a study's output"), qPrintable(error));
        QVERIFY(!e->openStudy(dir.filePath("none.json"), &error));
        QVERIFY2(error.contains("none.json"), qPrintable(error));
    }

    // Sweeps accumulate in a history: a new one does not lose the last, each can be shown again
    // (its table as it was) and deleted.
    void sweepsAccumulateInAHistory()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case6-direct-17hz.json"), 1));
        ExperimentsPanel* e = w.experiments();
        QSignalSpy done(e, &ExperimentsPanel::finished);
        QVERIFY(e->runSweep(1, 3, "bac.noise=0.1,0.2"));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 60000);
        const QString first = e->tableCsv();
        QCOMPARE(e->tableModel()->rowCount(), 2);
        QVERIFY(e->runSweep(4, 5));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 2, 60000);
        QCOMPARE(e->tableModel()->rowCount(), 1);
        const QString second = e->tableCsv();
        QCOMPARE(e->historyCount(), 2);
        QVERIFY2(e->historyTitle(0).contains("seeds 1-3, a grid"), qPrintable(e->historyTitle(0)));
        QVERIFY(e->historyTitle(1).contains("seeds 4-5"));
        auto* box = e->findChild<QComboBox*>("sweepHistory");
        QCOMPARE(box->count(), 2);
        QCOMPARE(box->currentIndex(), 1);
        e->showHistory(0);
        QCOMPARE(e->tableCsv(), first);
        QCOMPARE(box->currentIndex(), 0);
        e->showHistory(1);
        QCOMPARE(e->tableCsv(), second);
        e->deleteHistory(1);
        QCOMPARE(e->historyCount(), 1);
        QCOMPARE(e->tableCsv(), first);
        e->deleteHistory(0);
        QCOMPARE(e->historyCount(), 0);
        QCOMPARE(e->tableModel()->rowCount(), 0);
    }

    // The event log: opens, phase changes, edits old → new, saves, errors, resets, each with
    // the trial and step; exported as text.
    void eventLogRecordsWhatHappened()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table2-indirect-erl.json"), 2));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.phases.size() == 4; }));
        QTRY_VERIFY_WITH_TIMEOUT(!w.events().isEmpty(), 5000);
        QVERIFY2(w.events().first().contains("opened preset") && w.events().first().contains("seed 2"),
                 qPrintable(w.events().join('\n')));
        QSignalSpy applied(&w, &MainWindow::parameterApplied);
        QVERIFY(w.parameters()->enter("bac.noise", "0.1"));
        QTRY_VERIFY_WITH_TIMEOUT(applied.count() == 1, 5000);
        QVERIFY(w.events().last().contains("edited Exploration noise σ (levels[0].noise): 0.2 → 0.1"));
        QVERIFY(w.events().last().startsWith("[trial 1, step 0]"));
        // A text key edited from the phase stepper names its old value too.
        auto* automatic = w.findChild<QCheckBox*>("autoSwitch");
        const bool wasAuto = automatic->isChecked();
        automatic->click();
        const QString expected = QString("(phases.switching): ") + (wasAuto ? "auto → budget" : "budget → auto");
        QTRY_VERIFY2_WITH_TIMEOUT(w.events().last().contains(expected), qPrintable(w.events().last()), 5000);
        QMetaObject::invokeMethod(w.worker(), "advancePhase");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.phaseIndex == 1; }));
        QTRY_VERIFY_WITH_TIMEOUT(w.events().last().contains("phase II started"), 5000);
        QTemporaryDir dir;
        QSignalSpy saved(&w, &MainWindow::agentSaved);
        w.saveAgent(dir.filePath("a.json"));
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 5000);
        QVERIFY(w.events().last().contains("saved agent to " + dir.filePath("a.json")));
        QVERIFY(!w.openPreset(dir.filePath("missing.json"), 1));
        QVERIFY(w.events().last().contains("not loaded"));
        w.findChild<QAction*>("reset")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(!w.events().filter(QRegularExpression("\\] reset$")).isEmpty(), 5000);
        const QString out = dir.filePath("events.txt");
        QVERIFY(w.exportEvents(out));
        QFile f(out);
        QVERIFY(f.open(QIODevice::ReadOnly | QIODevice::Text));
        QCOMPARE(QString::fromUtf8(f.readAll()), w.events().join('\n') + '\n');
        QCOMPARE(w.findChild<QPlainTextEdit*>("eventLog")->toPlainText(), w.events().join('\n'));
    }

    void failedAgentLoadShowsADialogAndKeepsTheRun()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QStringList shown;
        answers(w).error = [&shown](const QString& title, const QString& message) { shown << title << message; };
        QVERIFY(w.openPreset(preset("table1-case2-indirect-25hz.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QMetaObject::invokeMethod(w.worker(), "stepTrial");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials == 1; }));
        const qint64 steps = w.lastSnapshot().totalSteps;
        const QString title = w.windowTitle();
        QTemporaryDir dir;
        QFile bad(dir.filePath("bad-agent.json"));
        QVERIFY(bad.open(QIODevice::WriteOnly));
        bad.write(R"({"format": "hbac-agent", "format_version": 3, "seed": 1, "config": {"bac": {"gamma": 7}}, "engine": {}})");
        bad.close();
        QSignalSpy rejected(&w, &MainWindow::agentRejected);
        QVERIFY(w.openFile(bad.fileName(), true));
        QTRY_VERIFY_WITH_TIMEOUT(rejected.count() == 1, 5000);
        QCOMPARE(shown.size(), 2);
        QCOMPARE(shown[0], QString("Cannot open agent"));
        QVERIFY2(shown[1].contains("bad-agent.json") && shown[1].contains("bac.gamma")
                     && shown[1].contains("The current run goes on"),
                 qPrintable(shown[1]));
        drain(w);
        QCOMPARE(w.presetPath(), preset("table1-case2-indirect-25hz.json"));
        QCOMPARE(w.windowTitle(), title);
        QCOMPARE(w.lastSnapshot().totalSteps, steps);
        // Opened by a script (not interactive): no dialog, the signal only.
        QVERIFY(w.openFile(bad.fileName(), false));
        QTRY_VERIFY_WITH_TIMEOUT(rejected.count() == 2, 5000);
        QCOMPARE(shown.size(), 2);
        // A good agent loads and names the window.
        QSignalSpy saved(&w, &MainWindow::agentSaved);
        const QString good = dir.filePath("good-agent.json");
        w.saveAgent(good);
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 5000);
        QSignalSpy loaded(&w, &MainWindow::agentLoaded);
        QVERIFY(w.openFile(good, true));
        QTRY_VERIFY_WITH_TIMEOUT(loaded.count() == 1, 5000);
        QCOMPARE(loaded.first().at(0).toString(), good);
        QCOMPARE(w.presetPath(), good);
        QVERIFY(w.windowTitle().contains("good-agent"));
        QCOMPARE(shown.size(), 2);
        // Cut short (a copy that stopped): said in words, as neither a preset nor an agent,
        // the reader's text only as the detail; the run goes on.
        QFile whole(good), cut(dir.filePath("cut-agent.json"));
        QVERIFY(whole.open(QIODevice::ReadOnly) && cut.open(QIODevice::WriteOnly));
        const QByteArray bytes = whole.readAll();
        cut.write(bytes.left(bytes.size() / 2));
        cut.close();
        QVERIFY(!w.openFile(cut.fileName(), true));
        QCOMPARE(shown.size(), 4);
        QCOMPARE(shown[2], QString("Cannot open cut-agent.json"));
        QVERIFY2(shown[3].startsWith("cut-agent.json cannot be opened: it is not complete JSON") && shown[3].contains("cut short")
                     && shown[3].contains("The current run goes on unchanged") && shown[3].contains("Detail: "),
                 qPrintable(shown[3]));
        QVERIFY(!shown[3].contains("preset '"));
        QCOMPARE(w.presetPath(), good);
    }

    void settingsAreValidatedLikeAnyInput()
    {
        QTemporaryDir dir;
        {
            QSettings st;
            st.setValue("view/zoom", std::numeric_limits<double>::quiet_NaN());
            QStringList recent;
            for (int i = 0; i < 20000; ++i) // (writing them is slow under the sanitizers)
                recent << QString("relative/%1.json").arg(i);
            recent.prepend("");
            st.setValue("recent/files", recent);
        }
        {
            MainWindow w;
            QCOMPARE(w.zoom(), 1.0); // not NaN
            QVERIFY(MainWindow::recentFiles().isEmpty()); // none of them is an existing absolute path
            w.setQuestions(nullptr);
            // Opening a preset, then an agent: the agent is a recent file, never the last preset.
            const QString p = preset("table1-case2-indirect-25hz.json");
            QVERIFY(w.openPreset(p, 1));
            QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
            QTRY_COMPARE_WITH_TIMEOUT(QSettings().value("files/lastPreset").toString(), QFileInfo(p).absoluteFilePath(), 5000);
            const QString agent = dir.filePath("agent.json");
            QSignalSpy saved(&w, &MainWindow::agentSaved);
            w.saveAgent(agent);
            QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 5000);
            QSignalSpy loaded(w.worker(), &TrainingWorker::loaded);
            w.openFile(agent);
            QTRY_VERIFY_WITH_TIMEOUT(loaded.count() == 1, 5000);
            drain(w);
            QCOMPARE(QSettings().value("files/lastPreset").toString(), QFileInfo(p).absoluteFilePath());
            const QStringList recent = MainWindow::recentFiles();
            QVERIFY(recent.size() <= MainWindow::kMaxRecent);
            QCOMPARE(recent.value(0), QFileInfo(agent).absoluteFilePath());
        }
        QSettings().remove("recent/files");
        QSettings().remove("files/lastPreset");
        QSettings().remove("view/zoom");
    }

    void finishedAgentsOpenAndShowTheFinishedRun()
    {
        // Agents saved after their run ended (success, and the trial limit) open by File -> Open's
        // path and by drag and drop, and the window shows the finished run.
        QTemporaryDir dir;
        struct Case {
            const char* preset;
            std::uint64_t seed;
        };
        for (const Case& k : {Case{"table2-direct-erl.json", 2}, Case{"table1-case5-direct-25hz.json", 2}}) {
            hbac::Trainer t(hbac::loadPreset(preset(k.preset).toStdString()), k.seed);
            while (!t.finished())
                t.step();
            const bool success = t.result().success;
            const qint64 steps = t.totalSteps();
            const int trials = t.trials();
            const QString path = dir.filePath(QString::fromLatin1(k.preset));
            hbac::saveAgent(t, path.toStdString());
            for (bool drop : {false, true}) {
                MainWindow w;
                w.setQuestions(nullptr);
                QSignalSpy rejected(&w, &MainWindow::agentRejected);
                if (drop) {
                    QMimeData mime;
                    mime.setUrls({QUrl::fromLocalFile(path)});
                    // As a drag from a file manager delivers it: enter, then drop.
                    QDragEnterEvent enter(QPoint(20, 20), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
                    static_cast<QObject&>(w).event(&enter);
                    QVERIFY(enter.isAccepted());
                    QDropEvent e(QPointF(20, 20), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
                    static_cast<QObject&>(w).event(&e);
                } else {
                    QVERIFY(w.openFile(path));
                }
                QVERIFY2(waitFor(w, [&](const Snapshot& s) { return s.finished && s.totalSteps == steps; }),
                         qPrintable(rejected.isEmpty() ? QString("not shown (drop %1, %2 steps of %3, finished %4)")
                                                             .arg(drop).arg(w.lastSnapshot().totalSteps).arg(steps).arg(w.lastSnapshot().finished)
                                                       : rejected.first().at(0).toString()));
                QCOMPARE(rejected.count(), 0);
                const Snapshot& s = w.lastSnapshot();
                QCOMPARE(s.success, success);
                QCOMPARE(s.trials, trials);
                QVERIFY(!s.phases.empty() && s.phases.back().finished);
                QCOMPARE(w.plots()->trialPoints(), trials);
            }
        }
    }

    void exportsWriteEveryFormat()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table2-indirect-erl.json"), 1));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        w.setSpeedText("max");
        QMetaObject::invokeMethod(w.worker(), "start");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return s.trials > 60; }));
        QMetaObject::invokeMethod(w.worker(), "pause");
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.running; }));
        QTemporaryDir dir;
        const QStringList files = w.exportAll(dir.path(), 900, 500);
        QCOMPARE(files.size(), 4 * 4 + 2);
        for (const QString& f : files)
            QVERIFY2(QFileInfo(f).size() > 100, qPrintable(f));
        const QString stem = dir.filePath("steps-per-trial");
        QImage png(stem + ".png");
        QCOMPARE(png.size(), QSize(900, 500));
        QFile pdf(stem + ".pdf"), svg(stem + ".svg"), csv(stem + ".csv");
        QVERIFY(pdf.open(QIODevice::ReadOnly) && pdf.read(5) == "%PDF-");
        QVERIFY(svg.open(QIODevice::ReadOnly));
        const QByteArray svgText = svg.readAll();
        QVERIFY(svgText.contains("<svg") && svgText.contains("width=\"900"));
        QVERIFY(csv.open(QIODevice::ReadOnly));
        const QByteArray header = csv.readLine();
        QVERIFY2(header.contains("trial") && header.contains("steps per trial"), header.constData());
        QFile metrics(dir.filePath("metrics.csv"));
        QVERIFY(metrics.open(QIODevice::ReadOnly));
        QCOMPARE(metrics.readLine().trimmed(), QByteArray("phase,trial,steps,delta_1"));
        QVERIFY(QImage(dir.filePath("cart-pole.png")).width() > 100);
        QString error;
        QVERIFY(!TrainingPlots::exportPlot(w.plots()->stepsPlot(), dir.filePath("x.gif"), 10, 10, &error));
        QVERIFY(error.contains("png, pdf or svg"));
        // Exports go through the one writer: a read-only file is kept, a symlink written through,
        // a device written in place, and nothing is left beside them.
        QFile ro(dir.filePath("ro.png"));
        QVERIFY(ro.open(QIODevice::WriteOnly));
        ro.write("keep");
        ro.close();
        QVERIFY(ro.setPermissions(QFile::ReadOwner));
        QVERIFY(!TrainingPlots::exportPlot(w.plots()->stepsPlot(), ro.fileName(), 300, 200, &error));
        QVERIFY2(error.contains("read-only"), qPrintable(error));
        QVERIFY(ro.open(QIODevice::ReadOnly));
        QCOMPARE(ro.readAll(), QByteArray("keep"));
        QVERIFY(QFile::link(dir.filePath("steps-per-trial.png"), dir.filePath("link.png")));
        QVERIFY(TrainingPlots::exportPlot(w.plots()->stepsPlot(), dir.filePath("link.png"), 300, 200, &error));
        QVERIFY(QFileInfo(dir.filePath("link.png")).isSymLink());
        QCOMPARE(QImage(dir.filePath("steps-per-trial.png")).size(), QSize(300, 200));
        QVERIFY(TrainingPlots::exportCsv(w.plots()->stepsPlot(), "/dev/null", &error));
        QVERIFY(!QFileInfo("/dev/null").isFile());
        for (const QString& name : QDir(dir.path()).entryList(QDir::Hidden | QDir::Files))
            QVERIFY2(!name.contains(".tmp-"), qPrintable(name));
    }

    // "Reproduce the paper" runs every experiment and, below each Table 1 case, the same seeds in
    // the paper's own setting (presets/paper/), as `hbac-cli reproduce` does.
    void reproduceRunsThePaperSettingBelowEachCase()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case1-indirect-50hz.json"), 1));
        ExperimentsPanel* e = w.experiments();
        QSignalSpy done(e, &ExperimentsPanel::finished);
        e->reproducePaper();
        QVERIFY2(e->running(), qPrintable(e->lastError()));
        int runs = 0;
        for (const hbac::PaperRow& r : hbac::paperRows())
            runs += r.seeds * (r.paperSetting ? 2 : 1);
        QTRY_COMPARE(e->findChild<QProgressBar*>()->maximum(), runs);
        QTRY_VERIFY_WITH_TIMEOUT(e->tableModel()->rowCount() >= 2, 120000);
        e->cancel();
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 60000);
        QCOMPARE(e->tableModel()->text(0, 0), QString("Table 1, case 1: Indirect, 50 Hz"));
        QCOMPARE(e->tableModel()->text(1, 0), QString("Table 1, case 1: Indirect, 50 Hz, paper's setting"));
        QCOMPARE(e->tableModel()->text(1, 4), QString("6/30")); // the paper's figure beside it
        // The row is the paper preset's sweep.
        hbac::GridSweepSpec spec;
        spec.preset = preset("paper/table1-case1-indirect-50hz.json").toStdString();
        spec.base = hbac::loadPreset(spec.preset);
        spec.firstSeed = 1;
        spec.lastSeed = 30;
        spec.curves = true; // the panel draws learning curves from every run's trials
        const nlohmann::json expected = hbac::runGridSweep(spec, 2);
        QCOMPARE(e->tableModel()->text(1, 2), QString("%1/30").arg(expected["successes"].get<int>()));
        QVERIFY(e->results().at(1)["runs"] == expected["runs"]);
    }

    void experimentsPanelRunsASweep()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case6-direct-17hz.json"), 1));
        ExperimentsPanel* e = w.experiments();
        QSignalSpy done(e, &ExperimentsPanel::finished);
        QVERIFY(e->runSweep(1, 4, "experiment.max_trials=150 bac.noise=0.1,0.2"));
        QVERIFY(e->running());
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 60000);
        QCOMPARE(done.first().at(0).toBool(), false);
        QCOMPARE(e->tableModel()->rowCount(), 2); // one row per grid cell
        const auto& cells = e->results().at(0)["cells"];
        for (int row = 0; row < 2; ++row) {
            const auto& c = cells[static_cast<std::size_t>(row)];
            QCOMPARE(e->tableModel()->text(row, 2),
                     QString("%1/%2").arg(c["successes"].get<int>()).arg(c["experiments"].get<int>()));
            QVERIFY(e->tableModel()->text(row, 1).contains("bac.noise="));
            // N_ave and M_ave: mean ± sample standard deviation over the successful runs.
            std::vector<double> n, m;
            for (const auto& r : c["runs"])
                if (r["success"].get<bool>()) {
                    n.push_back(r["trials_to_success"].get<double>());
                    m.push_back(r["steps_to_success"].get<double>());
                }
            auto meanSd = [](const std::vector<double>& v) {
                if (v.empty())
                    return QString("—");
                double mean = 0.0, ss = 0.0;
                for (double x : v)
                    mean += x / static_cast<double>(v.size());
                for (double x : v)
                    ss += (x - mean) * (x - mean);
                if (v.size() == 1) // one value has no spread
                    return QString("%1 ± —").arg(std::llround(mean));
                const double sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
                return QString("%1 ± %2").arg(std::llround(mean)).arg(std::llround(sd));
            };
            QCOMPARE(e->tableModel()->text(row, 5), meanSd(n));
            QCOMPARE(e->tableModel()->text(row, 8), meanSd(m));
            // Beside them the medians, and beside the success count its 95 % Wilson interval.
            auto rounded = [](const nlohmann::json& v) {
                return v.is_null() ? QString("—") : QString::number(std::llround(v.get<double>()));
            };
            QCOMPARE(e->tableModel()->text(row, 6), rounded(c["median_trials_to_success"]));
            QCOMPARE(e->tableModel()->text(row, 9), rounded(c["median_steps_to_success"]));
            const hbac::Interval ci = hbac::wilsonInterval(c["successes"].get<int>(), c["experiments"].get<int>());
            QCOMPARE(e->tableModel()->text(row, 3),
                     QString("%1–%2 %").arg(std::llround(100.0 * ci.lo)).arg(std::llround(100.0 * ci.hi)));
            const auto& phase = c["phases"][0];
            QCOMPARE(e->tableModel()->text(row, 11),
                     QString("%1: %2 / %3").arg(QString::fromStdString(phase["name"].get<std::string>()))
                         .arg(std::llround(phase["mean_trials"].get<double>()))
                         .arg(std::llround(phase["mean_steps"].get<double>())));
            QCOMPARE(e->tableModel()->text(row, 12), QString("—")); // no controls asked for
        }
        QVERIFY(cells[0]["successes"].get<int>() + cells[1]["successes"].get<int>() > 0);
        // With Controls checked, every seed runs also with the top level held at zero (a single
        // level: its untrained network, frozen), and the last column says how many need it.
        e->controlsBox()->setChecked(true);
        QVERIFY(e->runSweep(1, 4, ""));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 2, 60000);
        const auto& held = e->results().back();
        QVERIFY(held.contains("successes_needing_top_level"));
        QCOMPARE(e->tableModel()->text(e->tableModel()->rowCount() - 1, 12),
                 QString("%1/4 (%2 need it)").arg(held["successes_without_top_level"].get<int>())
                     .arg(held["successes_needing_top_level"].get<int>()));
        // ... and the next each control with its paired test (a single level has only `top`).
        const auto& top = held["paired"]["top"];
        const double p = top["p"].get<double>();
        QCOMPARE(e->tableModel()->text(e->tableModel()->rowCount() - 1, 13),
                 QString("top %1/4 (%2 : %3, %4)").arg(top["control"].get<int>())
                     .arg(top["treatment_only"].get<int>()).arg(top["control_only"].get<int>())
                     .arg(p < 0.001 ? QString("p < 0.001") : "p = " + QString::number(p, 'g', 3)));
    }

    void experimentsPanelDrawsCurvesAndAHeatmapThatOpensCells()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table1-case6-direct-17hz.json"), 1));
        w.resize(1400, 900);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        ExperimentsPanel* e = w.experiments();
        QSignalSpy done(e, &ExperimentsPanel::finished);
        QVERIFY(e->runSweep(1, 3, "experiment.max_trials=150,200 bac.noise=0.1,0.2,0.3"));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 60000);
        const auto& cells = e->results().at(0)["cells"];
        QCOMPARE(cells.size(), std::size_t(6));

        // One curve per cell, its median at each trial the median over the cell's runs.
        QCOMPARE(e->curves()->bandCount(), 6);
        QCustomPlot* cp = e->curves()->plot();
        QCOMPARE(cp->graphCount(), 18); // third quartile, first quartile, median per cell
        for (int c = 0; c < 6; ++c) {
            std::vector<std::vector<double>> runs;
            for (const auto& r : cells[static_cast<std::size_t>(c)]["runs"])
                runs.push_back(r["trial_steps"].get<std::vector<double>>());
            QCOMPARE(static_cast<int>(runs.size()), 3);
            std::vector<double> first{runs[0][0], runs[1][0], runs[2][0]};
            std::sort(first.begin(), first.end());
            QCPGraph* median = cp->graph(3 * c + 2);
            QVERIFY(median->name().contains(QString::fromStdString(cells[static_cast<std::size_t>(c)]["params"]["bac.noise"].get<std::string>())));
            QCOMPARE(median->data()->at(0)->value, first[1]);
            const hbac::CurveBand band = hbac::learningCurve(runs);
            QCOMPARE(median->data()->size(), static_cast<int>(band.median.size()));
            QCOMPARE(cp->graph(3 * c + 1)->data()->at(0)->value, band.lower[0]);
            QCOMPARE(cp->graph(3 * c)->data()->at(0)->value, band.upper[0]);
        }

        // The heatmap: x the first key, y the second; cell (ix, iy) is result cell ix * 3 + iy.
        SweepHeatmap* h = e->heatmap();
        QVERIFY(h->hasGrid());
        auto* map = qobject_cast<QCPColorMap*>(h->successPlot()->plottable(0));
        auto* trialsMap = qobject_cast<QCPColorMap*>(h->trialsPlot()->plottable(0));
        QVERIFY(map && trialsMap);
        QCOMPARE(map->data()->keySize(), 2);
        QCOMPARE(map->data()->valueSize(), 3);
        for (int ix = 0; ix < 2; ++ix)
            for (int iy = 0; iy < 3; ++iy) {
                const auto& c = cells[static_cast<std::size_t>(ix * 3 + iy)];
                QCOMPARE(map->data()->cell(ix, iy),
                         c["successes"].get<double>() / c["experiments"].get<double>());
                if (c["mean_trials_to_success"].is_null())
                    QVERIFY(std::isnan(trialsMap->data()->cell(ix, iy)));
                else
                    QCOMPARE(trialsMap->data()->cell(ix, iy), c["mean_trials_to_success"].get<double>());
            }

        // Each cell's parameters are the values its axes' ticks name.
        auto tick = [](QCPAxis* a, int i) {
            return qSharedPointerDynamicCast<QCPAxisTickerText>(a->ticker())->ticks().value(i);
        };
        for (int ix = 0; ix < 2; ++ix)
            for (int iy = 0; iy < 3; ++iy) {
                const auto& params = cells[static_cast<std::size_t>(ix * 3 + iy)]["params"];
                QCOMPARE(QString::fromStdString(params["experiment.max_trials"].get<std::string>()),
                         tick(h->successPlot()->xAxis, ix));
                QCOMPARE(QString::fromStdString(params["bac.noise"].get<std::string>()),
                         tick(h->successPlot()->yAxis, iy));
            }
        QCOMPARE(h->successPlot()->xAxis->label(), QString("experiment.max_trials"));

        // Clicking a cell opens its configuration in the interactive run.
        QVERIFY(w.showPanel("heatmap"));
        QCOMPARE(e->views()->currentWidget(), static_cast<QWidget*>(h));
        flushEvents();
        h->successPlot()->replot();
        QSignalSpy opened(e, &ExperimentsPanel::configurationRequested);
        // A cell opens any of its seeds: the list names each with its outcome.
        QStringList offered;
        e->chooseSeed = [&offered](const QStringList& seeds) {
            offered = seeds;
            return 2;
        };
        QTest::mouseClick(h->successPlot(), Qt::LeftButton, {}, h->cellCentre(1, 2));
        QCOMPARE(opened.count(), 1);
        QCOMPARE(opened.first().at(1).toStringList(),
                 (QStringList{"experiment.max_trials=200", "bac.noise=0.3"}));
        QCOMPARE(offered.size(), 3);
        for (int k = 0; k < 3; ++k) {
            const auto& run = cells[5]["runs"][static_cast<std::size_t>(k)];
            QVERIFY2(offered[k].startsWith(QString("seed %1: %2").arg(k + 1).arg(run["success"].get<bool>() ? "success" : "no success")),
                     qPrintable(offered[k]));
        }
        QCOMPARE(opened.first().at(2).toULongLong(), 3ULL);
        e->chooseSeed = [](const QStringList&) { return 0; };
        QTest::mouseClick(h->successPlot(), Qt::LeftButton, {}, h->cellCentre(0, 1));
        QCOMPARE(opened.count(), 2);
        QCOMPARE(opened.last().at(1).toStringList(),
                 (QStringList{"experiment.max_trials=150", "bac.noise=0.2"}));
        QTest::mouseClick(h->successPlot(), Qt::LeftButton, {}, h->cellCentre(1, 2));
        auto noise = [&w] { // the panel's editors are made anew for each loaded preset
            auto* box = w.parameters()->editor("bac.noise");
            return box ? box->text().toDouble() : -1.0;
        };
        QTRY_COMPARE_WITH_TIMEOUT(noise(), 0.3, 5000);
        QCOMPARE(w.presetPath(), preset("table1-case6-direct-17hz.json"));

        // Exports: the table as CSV and Markdown, matching the table; the plots in every format.
        QTemporaryDir dir;
        QString error;
        const QStringList files = e->exportAll(dir.path(), &error, 800, 500);
        QVERIFY2(!files.isEmpty(), qPrintable(error));
        QCOMPARE(files.size(), 3 + 3 * 3 + 1);
        QFile csv(dir.filePath("table.csv"));
        QVERIFY(csv.open(QIODevice::ReadOnly | QIODevice::Text));
        const QStringList lines = QString::fromUtf8(csv.readAll()).split('\n', Qt::SkipEmptyParts);
        QCOMPARE(lines.size(), 1 + e->tableModel()->rowCount());
        QVERIFY(lines[0].startsWith("experiment,cell,SR,"));
        QVERIFY(lines[2].contains(e->tableModel()->text(1, 1)));
        QVERIFY(lines[2].contains("," + e->tableModel()->text(1, 2) + ","));
        QFile md(dir.filePath("table.md"));
        QVERIFY(md.open(QIODevice::ReadOnly | QIODevice::Text));
        const QStringList mdLines = QString::fromUtf8(md.readAll()).split('\n', Qt::SkipEmptyParts);
        QCOMPARE(mdLines.size(), 2 + e->tableModel()->rowCount());
        QVERIFY(mdLines[1].startsWith("|---|"));
        QVERIFY(mdLines[3].contains("| " + e->tableModel()->text(1, 2) + " |"));
        QCOMPARE(QImage(dir.filePath("heatmap-success-ratio.png")).size(), QSize(800, 500));
        QFile svg(dir.filePath("learning-curves.svg"));
        QVERIFY(svg.open(QIODevice::ReadOnly) && svg.readAll().contains("<svg"));
        QFile pdf(dir.filePath("heatmap-mean-trials.pdf"));
        QVERIFY(pdf.open(QIODevice::ReadOnly) && pdf.read(5) == "%PDF-");
        QFile results(dir.filePath("results.json"));
        QVERIFY(results.open(QIODevice::ReadOnly));
        QCOMPARE(nlohmann::json::parse(results.readAll().toStdString())[0]["cells"].size(), std::size_t(6));
        QVERIFY(!e->exportTable(dir.filePath("table.txt"), &error));
        QVERIFY(error.contains("csv or md"));

        // A second sweep replaces the curves, or overlays them when asked.
        done.clear();
        QVERIFY(e->runSweep(1, 2, "experiment.max_trials=100"));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 60000);
        QCOMPARE(e->curves()->bandCount(), 1);
        e->overlayBox()->setChecked(true);
        done.clear();
        QVERIFY(e->runSweep(1, 2, "bac.noise=0.1,0.2"));
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 60000);
        QCOMPARE(e->curves()->bandCount(), 3);
        // A one-key grid is a one-row heatmap. This sweep ran on the opened cell's configuration
        // (max_trials=200, noise=0.3) with noise on the grid: its cells open with both.
        map = qobject_cast<QCPColorMap*>(h->successPlot()->plottable(0));
        QCOMPARE(map->data()->keySize(), 2);
        QCOMPARE(map->data()->valueSize(), 1);
        h->successPlot()->replot();
        QTest::mouseClick(h->successPlot(), Qt::LeftButton, {}, h->cellCentre(0, 0));
        QCOMPARE(opened.last().at(1).toStringList(),
                 (QStringList{"experiment.max_trials=200", "bac.noise=0.1"}));
        QVERIFY(!e->runSweep(1, 2, "bac.noise=0.1 bac.noise=0.2"));
        QVERIFY(e->lastError().contains("'bac.noise' is on two axes"));
        QVERIFY(!e->runSweep(1, 2, "bac.nosie=0.1"));
        QVERIFY(e->lastError().contains("unknown key 'bac.nosie'"));
        // The k1 x k2 button fills in the RI tuning grid.
        QTest::mouseClick(e->findChild<QPushButton*>("riTuning"), Qt::LeftButton);
        QCOMPARE(e->findChild<QLineEdit*>("grid")->text(), ExperimentsPanel::riTuningGrid());
    }

    void lessonsShowTheTextOfTheRunningPhase()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        // The Lessons menu lists the lessons by title.
        QMenu* lessons = nullptr;
        for (QAction* a : w.menuBar()->actions())
            if (a->text().remove('&') == "Lessons")
                lessons = a->menu();
        QVERIFY(lessons);
        QCOMPARE(lessons->actions().size(), 7);
        QVERIFY(lessons->actions()[4]->text().startsWith("Lesson 5: Roles from time constants"));
        QVERIFY(lessons->actions()[5]->text().startsWith("Lesson 6: Three levels"));
        QVERIFY(lessons->actions()[6]->text().startsWith("Lesson 7: Two plan components"));
        QVERIFY(lessons->actions()[2]->text().startsWith("Lesson 3: Two levels"));
        lessons->actions()[2]->trigger(); // opens at the lesson's own seed
        QTRY_VERIFY_WITH_TIMEOUT(w.lesson()->hasLesson(), 5000);
        QVERIFY(w.presetPath().endsWith("lessons/3-two-level-phases.json"));
        w.show();
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        QVERIFY(waitFor(w, [](const Snapshot& s) { return !s.phases.empty(); }));
        QTRY_COMPARE_WITH_TIMEOUT(w.lesson()->phase(), QString("I"), 5000);
        const hbac::Config c = hbac::loadPreset(w.presetPath().toStdString());
        QCOMPARE(w.lesson()->currentStepText(),
                 QString::fromStdString(c.lesson.steps[0].watch + "\n" + c.lesson.steps[0].equation + "\n"
                                        + c.lesson.steps[0].next));
        QVERIFY(w.lesson()->browser()->toPlainText().contains("Phase I — running now"));
        // Advancing the phase moves the lesson on.
        QTest::keyClick(&w, Qt::Key_N, Qt::ControlModifier);
        QTRY_COMPARE_WITH_TIMEOUT(w.lesson()->phase(), QString("II"), 5000);
        QVERIFY(w.lesson()->currentStepText().contains("eq. 40"));
        QVERIFY(w.lesson()->browser()->toPlainText().contains("Phase II — running now"));
        // A lesson that does not fit its run says so; a finished run is no longer "running".
        LessonPanel panel;
        hbac::Lesson odd;
        odd.title = "t";
        odd.steps = {hbac::LessonStep{"learning", "w", "eq. 10", "n"}, hbac::LessonStep{"II", "w", "eq. 40", "n"}};
        panel.setLesson(odd);
        panel.setRunPhases({"learning"});
        QVERIFY(panel.mismatch().contains("step for phase II, which this run does not have"));
        QVERIFY(panel.browser()->toPlainText().contains("which this run does not have"));
        panel.setRunPhases({"learning", "II"});
        QVERIFY(panel.mismatch().isEmpty());
        panel.setPhase("learning");
        QVERIFY(panel.browser()->toPlainText().contains("running now"));
        panel.setFinished(true);
        QVERIFY(!panel.browser()->toPlainText().contains("running now"));
        QVERIFY(panel.browser()->toPlainText().contains("The run has ended"));
        // A preset without a lesson says so.
        QVERIFY(w.openPreset(preset("table1-case3-indirect-17hz.json"), 1));
        QTRY_VERIFY_WITH_TIMEOUT(!w.lesson()->hasLesson(), 5000);
        QVERIFY(w.lesson()->browser()->toPlainText().contains("no lesson"));
    }

    void presenterModeZoomAndThemeScaleAndRecolourEverything()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        w.setZoom(1.0);
        w.setPresenterMode(false);
        QVERIFY(w.setTheme("light"));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        const double base = QApplication::font().pointSizeF();
        const double axis = w.plots()->stepsPlot()->xAxis->labelFont().pointSizeF();
        QVERIFY(base > 0 && axis > 0);
        // The toggle scales the text of the window and of every plot.
        w.findChild<QAction*>("presenterMode")->trigger();
        QVERIFY(w.presenterMode());
        QCOMPARE(QApplication::font().pointSizeF(), base * 1.6);
        QCOMPARE(w.plots()->stepsPlot()->xAxis->labelFont().pointSizeF(), base * 1.6);
        QCOMPARE(w.experiments()->curves()->plot()->yAxis->tickLabelFont().pointSizeF(), base * 1.6);
        QVERIFY(w.plots()->valuePlot()->graph(0)->pen().widthF() > 2.0); // 1.5 wide, times 1.8
        w.findChild<QAction*>("presenterMode")->trigger();
        QCOMPARE(QApplication::font().pointSizeF(), base);
        QCOMPARE(w.plots()->valuePlot()->graph(0)->pen().widthF(), 1.5);
        // Ctrl + and Ctrl - zoom, Ctrl 0 goes back.
        QTest::keyClick(&w, Qt::Key_Equal, Qt::ControlModifier);
        QCOMPARE(w.zoom(), 1.15);
        QVERIFY(QApplication::font().pointSizeF() > base);
        QTest::keyClick(&w, Qt::Key_Minus, Qt::ControlModifier);
        QTest::keyClick(&w, Qt::Key_Minus, Qt::ControlModifier);
        QVERIFY(w.zoom() < 1.0);
        QTest::keyClick(&w, Qt::Key_0, Qt::ControlModifier);
        QCOMPARE(w.zoom(), 1.0);
        QCOMPARE(QApplication::font().pointSizeF(), base);
        // Dark: the cart-pole view and the plots take the palette's colours.
        auto lightness = [](QWidget* widget) { return widget->grab().toImage().pixelColor(3, 3).lightness(); };
        QVERIFY(lightness(w.view()) > 200);
        QVERIFY(w.setTheme("dark"));
        flushEvents();
        QVERIFY(lightness(w.view()) < 60);
        w.plots()->stepsPlot()->replot();
        QVERIFY(lightness(w.plots()->stepsPlot()) < 60);
        QVERIFY(w.plots()->stepsPlot()->xAxis->labelColor().lightness() > 180);
        QVERIFY(!w.setTheme("purple"));
        QCOMPARE(w.theme(), QString("dark"));
        QVERIFY(w.setTheme("light"));
        flushEvents();
        QVERIFY(lightness(w.view()) > 200);
        QVERIFY(w.setTheme("system"));
    }

    void helpListsShortcutsWithoutClashes()
    {
        MainWindow w;
        const auto rows = w.shortcuts();
        QSet<QString> keys;
        bool start = false, zoom = false, presenter = false;
        for (const auto& [what, key] : rows) {
            QVERIFY2(!keys.contains(key), qPrintable("two commands on " + key));
            keys.insert(key);
            start = start || (what == "Run → Start" && key == "F5");
            zoom = zoom || what == "View → Zoom in";
            presenter = presenter || what == "View → Presenter mode";
        }
        QVERIFY(start && zoom && presenter);
        QVERIFY(rows.size() >= 15);
        QVERIFY(MainWindow::aboutText().contains(QString::fromLatin1(hbac::kVersion)));
        QVERIFY(MainWindow::paperReference().contains("Jameson"));
        QVERIFY(w.findChild<QAction*>("helpShortcuts") && w.findChild<QAction*>("helpAbout")
                && w.findChild<QAction*>("helpPaper"));
    }

    void everyParameterTooltipCitesThePaper()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        const QRegularExpression cite("(eqs?\\. ?[0-9c]|Sec\\. ?[0-9]|Table [12]|Fig)");
        for (const char* p : {"table1-case1-indirect-50hz.json", "ri-indirect.json"}) {
            QVERIFY(w.openPreset(preset(p), 1));
            QTRY_VERIFY_WITH_TIMEOUT(w.parameters()->editor("bac.noise") != nullptr, 5000);
            QTRY_VERIFY_WITH_TIMEOUT((w.parameters()->editor("ri.k1") != nullptr) == (QString(p) == "ri-indirect.json"), 5000);
            for (const QString& key : w.parameters()->keys())
                QVERIFY2(cite.match(w.parameters()->editor(key)->toolTip()).hasMatch(), qPrintable(key));
        }
    }

    void inspectorDockFollowsTheRunningEngine()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("table2-indirect-erl.json"), 2));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.showPanel("inspector"));
        NetworkInspector* n = w.inspector();
        n->setSelection(2, "critic");
        QMetaObject::invokeMethod(w.worker(), "start");
        // The dock asks the worker on its own and shows level 2's critic with its slice.
        QTRY_VERIFY_WITH_TIMEOUT(n->currentView().available && n->currentView().level == 2, 5000);
        QVERIFY(n->sliceShown());
        // ... and keeps following it while it learns.
        const auto firstStep = n->currentView().totalSteps;
        QTRY_VERIFY_WITH_TIMEOUT(n->currentView().totalSteps > firstStep, 5000);
        QVERIFY(std::isfinite(n->currentView().output[0]));
        n->setSelection(1, "action");
        QTRY_VERIFY_WITH_TIMEOUT(n->currentView().available && n->currentView().level == 1
                                     && !n->sliceShown(), 5000);
        QMetaObject::invokeMethod(w.worker(), "pause");
    }

    void experimentsPanelCancelsPromptly()
    {
        MainWindow w;
        w.setQuestions(nullptr);
        QVERIFY(w.openPreset(preset("ri-indirect.json"), 1));
        w.show();
        w.findChild<QDockWidget*>("experimentsDock")->raise();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        ExperimentsPanel* e = w.experiments();
        QVERIFY(e->cancelButton()->isVisible());
        QSignalSpy done(e, &ExperimentsPanel::finished);
        QVERIFY(e->runSweep(1, 30));
        QTRY_VERIFY(e->running());
        QTest::mouseClick(e->cancelButton(), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(done.count() == 1, 60000);
        QCOMPARE(done.first().at(0).toBool(), true);
        const auto& r = e->results().at(0);
        QVERIFY(r["cancelled"].get<bool>());
        QVERIFY(r["experiments"].get<int>() < 30);
        QCOMPARE(e->tableModel()->rowCount(), 1);
        QVERIFY(e->runButton()->isEnabled());
    }

    void cartPoleViewDrawsThePoleAtItsAngle()
    {
        CartPoleView v;
        v.resize(800, 400);
        CartPoleView::Frame f;
        f.x = 0.5;
        f.theta = 0.2;
        f.force = 5.0;
        f.planAngle = -0.15;
        v.setFrame(f);
        const QImage img = v.grab().toImage();
        const QPointF p = v.pivot(), tip = v.poleTip();
        // The tip leans right by sin(0.2) of the pole's length.
        QVERIFY(tip.x() > p.x());
        QVERIFY(std::abs(std::atan2(tip.x() - p.x(), p.y() - tip.y()) - 0.2) < 1e-9);
        auto isPole = [](QColor c) { return c.red() > 180 && c.green() > 110 && c.green() < 190 && c.blue() < 100; };
        const QPointF mid = p + 0.6 * (tip - p);
        QVERIFY2(isPole(img.pixelColor(mid.toPoint())), "no pole pixel along the pole");
        const QPointF mirror(2 * p.x() - mid.x(), mid.y()); // where a pole at -0.2 would be
        QVERIFY(!isPole(img.pixelColor(mirror.toPoint())));
        // Upright, the pole pixels are straight above the pivot.
        f.theta = 0.0;
        v.setFrame(f);
        const QImage up = v.grab().toImage();
        const QPointF above = v.pivot() + QPointF(0, -0.5 * (v.pivot().y() - v.poleTip().y()));
        QVERIFY(isPole(up.pixelColor(above.toPoint())));
    }
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
