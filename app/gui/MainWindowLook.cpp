// The main window's appearance: theme, zoom and presenter mode, fitting the screen, the View menu.
#include "MainWindow.h"
#include "ShellWord.h"

#include "CartPoleView.h"
#include "ExperimentsPanel.h"
#include "LessonPanel.h"
#include "NetworkInspector.h"
#include "ParameterPanel.h"
#include "PlotStyle.h"
#include "PhaseStepper.h"
#include "TrainingPlots.h"
#include "TrainingWorker.h"

#include "hbac/Files.hpp"
#include "hbac/AgentFile.hpp"
#include "hbac/Version.hpp"

#include <qcustomplot.h>

#include <QFile>

#include <nlohmann/json.hpp>

#include <QAction>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <QSettings>
#include <QUrl>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QCoreApplication>
#include <QActionGroup>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QHeaderView>
#include <QStyle>
#include <QStyleFactory>
#include <QTableWidget>
#include <QTextBrowser>
#include <QTabWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QClipboard>
#include <QGuiApplication>
#include <QLabel>
#include <QPlainTextEdit>
#include <QRegularExpression>
#include <QLineEdit>
#include <QUndoStack>
#include <QMenuBar>
#include <QMessageBox>
#include <QScreen>
#include <QScrollArea>
#include <QStatusBar>
#include <QTabBar>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

double MainWindow::scale() const
{
    return look_.scale();
}

void MainWindow::setPresenterMode(bool on)
{
    look_.setPresenter(on);
    if (controls_.presenterAction && controls_.presenterAction->isChecked() != on)
        controls_.presenterAction->setChecked(on);
    if (on && !layout_.presenter) {
        layout_.beforePresenter = saveState();
        layout_.geometryBeforePresenter = geometry();
        layout_.presenter = true;
        // The right column the window's whole height (the lesson gets room to be read) and the
        // plots under the cart-pole only.
        setCorner(Qt::TopRightCorner, Qt::RightDockWidgetArea);
        setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
        shortDockTitles(true);
        applyLook();
        QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
        fitToScreen();
        QTimer::singleShot(0, this, &MainWindow::arrangeForPresenter); // once laid out and shown
    } else if (!on && layout_.presenter) {
        layout_.presenter = false;
        setCorner(Qt::TopRightCorner, Qt::TopDockWidgetArea);
        setCorner(Qt::BottomRightCorner, Qt::BottomDockWidgetArea);
        shortDockTitles(false);
        applyLook();
        // The window and the docks as they were, once the smaller text is laid out (its minimum
        // sizes would otherwise clamp the docks). On a slow machine some of the text's layout
        // requests arrive late and move a dock by a pixel, so the layout is checked again until it
        // has stayed as it was for a few checks in a row.
        layout_.restoreChecks = 0;
        layout_.restoreSettled = 0;
        restoreLayoutBeforePresenter();
    } else {
        applyLook();
    }
}

void MainWindow::shortDockTitles(bool on)
{
    // The bottom tabs share the left column's width in presenter mode: each title one word, so
    // that at projector text size none is cut.
    struct Title {
        const char* dock;
        const char* full;
        const char* brief;
    };
    static const Title titles[] = {{"inspectorDock", QT_TR_NOOP("Network inspector"), QT_TR_NOOP("Networks")},
                                   {"eventLogDock", QT_TR_NOOP("Event log"), QT_TR_NOOP("Log")}};
    for (const Title& t : titles)
        if (auto* d = findChild<QDockWidget*>(t.dock))
            d->setWindowTitle(tr(on ? t.brief : t.full));
}

void MainWindow::restoreLayoutBeforePresenter()
{
    if (layout_.presenter)
        return; // presenter mode again meanwhile
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    const bool same = geometry() == layout_.geometryBeforePresenter && saveState() == layout_.beforePresenter;
    if (same) {
        ++layout_.restoreSettled;
    } else {
        layout_.restoreSettled = 0;
        setGeometry(layout_.geometryBeforePresenter);
        restoreState(layout_.beforePresenter);
    }
    constexpr int settledChecks = 4, maxChecks = 60; // 50 ms apart: at most three seconds
    if (layout_.restoreSettled < settledChecks && ++layout_.restoreChecks < maxChecks)
        QTimer::singleShot(layout_.restoreChecks == 1 ? 0 : 50, this, &MainWindow::restoreLayoutBeforePresenter);
}

void MainWindow::showEvent(QShowEvent* e)
{
    QMainWindow::showEvent(e);
    if (!layout_.shownOnce) {
        layout_.shownOnce = true;
        fitToScreen(); // now with the window manager's frame
        // The default layout on a small screen: the plots half of the window's final height
        // (set here, once it has it: sized before, the split depends on when the window shrank).
        auto* plots = findChild<QDockWidget*>("plotsDock");
        auto* lesson = findChild<QDockWidget*>("lessonDock");
        if (layout_.defaultLayout && plots && lesson && !tabifiedDockWidgets(lesson).isEmpty())
            resizeDocks({plots}, {height() / 2 - 15}, Qt::Vertical);
    }
}

void MainWindow::resizeEvent(QResizeEvent* e)
{
    QMainWindow::resizeEvent(e);
    // Whatever made it grow (larger text, a dock's new minimum), the window stays on its screen.
    const QScreen* sc = screen();
    if (sc && !sc->availableGeometry().contains(frameGeometry()))
        QTimer::singleShot(0, this, &MainWindow::fitToScreen);
}

void MainWindow::fitToScreen()
{
    const QScreen* s = screen();
    if (!s)
        return;
    const QRect avail = s->availableGeometry();
    const QRect frame = frameGeometry();
    const QSize decoration = frame.size() - size(); // the window manager's frame, if any
    const QSize fits(std::min(width(), avail.width() - decoration.width()),
                     std::min(height(), avail.height() - decoration.height()));
    if (fits != size())
        resize(fits);
    QRect moved = frameGeometry();
    moved.moveLeft(std::clamp(moved.left(), avail.left(), std::max(avail.left(), avail.right() - moved.width() + 1)));
    moved.moveTop(std::clamp(moved.top(), avail.top(), std::max(avail.top(), avail.bottom() - moved.height() + 1)));
    if (moved.topLeft() != frameGeometry().topLeft())
        move(moved.topLeft());
}

void MainWindow::arrangeForPresenter()
{
    // For a projector: the cart-pole and the plots of the whole run in the left column, the
    // lesson (Preset, Phases and Parameters a tab away on a small screen) the right column's
    // whole height.
    auto* plots = findChild<QDockWidget*>("plotsDock");
    auto* desc = findChild<QDockWidget*>("presetDock");
    auto* phases = findChild<QDockWidget*>("phasesDock");
    auto* params = findChild<QDockWidget*>("parametersDock");
    // On any screen the right column's panels are tabs of it, the lesson in front: stacked, each
    // would get a strip too small to read from the back of a room.
    const QList<QDockWidget*> panels{desc, docks_.lessonDock, phases, params};
    if (std::all_of(panels.begin(), panels.end(), [this](QDockWidget* d) {
            return d && !d->isFloating() && dockWidgetArea(d) == Qt::RightDockWidgetArea;
        })) {
        for (int i = 1; i < panels.size(); ++i)
            if (!tabifiedDockWidgets(panels[0]).contains(panels[i]))
                tabifyDockWidget(panels[i - 1], panels[i]);
    }
    docks_.lessonDock->raise();
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    if (!docks_.lessonDock->isFloating()) {
        // About a third of the width, or what the column's tabs need whole (at most 45 %).
        int column = static_cast<int>(width() * 0.36);
        for (const QTabBar* bar : findChildren<QTabBar*>(Qt::FindDirectChildrenOnly))
            for (int i = 0; i < bar->count(); ++i)
                if (bar->isVisible() && bar->tabText(i) == docks_.lessonDock->windowTitle())
                    column = std::max(column, bar->sizeHint().width() + 8);
        resizeDocks({docks_.lessonDock}, {std::min(column, static_cast<int>(width() * 0.45))}, Qt::Horizontal);
    }
    if (plots && !plots->isFloating()) {
        // The plots whole (with the dock's title and frame), and at least 45 % of the height.
        const int title = plots->titleBarWidget() ? plots->titleBarWidget()->sizeHint().height()
                                                  : style()->pixelMetric(QStyle::PM_TitleBarHeight, nullptr, plots);
        const int whole = docks_.plots->minimumSizeHint().height() + title + 8;
        resizeDocks({plots}, {std::max(static_cast<int>(height() * 0.45), whole)}, Qt::Vertical);
    }
    fitToScreen();
}

void MainWindow::setZoom(double zoom)
{
    look_.setZoom(zoom);
    applyLook();
}

bool MainWindow::setTheme(const QString& theme)
{
    if (!look_.setTheme(theme))
        return false;
    for (QAction* a : findChildren<QAction*>())
        if (a->property("theme").isValid())
            a->setChecked(a->property("theme").toString() == theme);
    applyLook();
    return true;
}

void MainWindow::applyLook()
{
    const QFont f = look_.applyFont();
    // A dock draws its title in the platform's dock-title font, read once when the dock is made,
    // unless the dock's own font differs from the application's: each dock is given the scaled
    // font, marked (a style strategy that changes no glyph) so that it differs, and the title
    // scales with the text.
    QFont titled = f;
    titled.setStyleStrategy(QFont::StyleStrategy(f.styleStrategy() | QFont::PreferQuality));
    for (QDockWidget* d : findChildren<QDockWidget*>())
        d->setFont(titled);
    const double lines = look_.lineScale(); // presenter lines thicker than its text
    docks_.view->setScale(lines); // lines; its text follows the font
    const QPalette pal = QApplication::palette();
    for (QCustomPlot* p : findChildren<QCustomPlot*>())
        stylePlot(p, f, lines, pal);
    // A live plot stays tall enough to read at any text size; on a small screen the Plots dock
    // scrolls instead of squeezing them.
    // In presenter mode at least 220 px: a plot read from the back of a room.
    const int lineHeight = QFontMetrics(f).height();
    for (QCustomPlot* p : docks_.plots->findChildren<QCustomPlot*>())
        p->setMinimumHeight(std::max(7 * lineHeight, look_.presenter() ? kPresenterPlotHeight : 0));
    // For a projector, the plots of the whole run only (steps per trial, and δ_i): the recent
    // steps' plots are too small to read from the back of a room at that text size.
    docks_.plots->setCompact(look_.presenter());
    if (docks_.lesson) {
        docks_.lesson->setPresenting(look_.presenter());
        docks_.lesson->refresh(); // its highlight follows the palette
    }
}

void MainWindow::changeEvent(QEvent* e)
{
    QMainWindow::changeEvent(e);
    // A desktop switching between light and dark while "system" is chosen.
    if (e->type() == QEvent::ApplicationPaletteChange && look_.desktopPaletteChanged())
        applyLook();
}

void MainWindow::buildViewMenu()
{
    QMenu* view = menuBar()->addMenu(tr("&View"));
    controls_.presenterAction = view->addAction(tr("&Presenter mode"));
    controls_.presenterAction->setObjectName("presenterMode");
    controls_.presenterAction->setCheckable(true);
    controls_.presenterAction->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_P));
    controls_.presenterAction->setToolTip(tr("Large text, thick lines and a large cart-pole, for a projector"));
    connect(controls_.presenterAction, &QAction::toggled, this, &MainWindow::setPresenterMode);
    QAction* in = view->addAction(tr("Zoom &in"), this, [this] { setZoom(look_.zoom() * 1.15); });
    in->setObjectName("zoomIn");
    in->setShortcuts({QKeySequence::ZoomIn, QKeySequence(Qt::CTRL | Qt::Key_Equal)});
    QAction* out = view->addAction(tr("Zoom &out"), this, [this] { setZoom(look_.zoom() / 1.15); });
    out->setObjectName("zoomOut");
    out->setShortcut(QKeySequence::ZoomOut);
    QAction* actual = view->addAction(tr("&Actual size"), this, [this] { setZoom(1.0); });
    actual->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_0));
    QMenu* theme = view->addMenu(tr("&Theme"));
    auto* group = new QActionGroup(this);
    for (const auto& [key, label] : {std::pair{"system", tr("Follow the &system")},
                                     std::pair{"light", tr("&Light")}, std::pair{"dark", tr("&Dark")}}) {
        QAction* a = theme->addAction(label);
        a->setCheckable(true);
        a->setProperty("theme", QString(key));
        a->setObjectName(QString("theme-%1").arg(key));
        a->setChecked(look_.theme() == key);
        group->addAction(a);
        const QString k = key;
        connect(a, &QAction::triggered, this, [this, k] { setTheme(k); });
    }
    view->addSeparator();
    QMenu* panels = view->addMenu(tr("&Panels"));
    for (QDockWidget* d : findChildren<QDockWidget*>())
        panels->addAction(d->toggleViewAction());
}
