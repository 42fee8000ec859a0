// The main window's help: keyboard shortcuts, the Help menu, the paper's reference and About.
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
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>

#include <cmath>

QList<QPair<QString, QString>> MainWindow::shortcuts() const
{
    QList<QPair<QString, QString>> rows;
    std::function<void(QMenu*, const QString&)> walk = [&](QMenu* m, const QString& path) {
        for (QAction* a : m->actions()) {
            QString text = a->text();
            text.remove('&');
            text.remove(QString::fromUtf8("…"));
            if (a->menu())
                walk(a->menu(), path + text + " → ");
            else if (!a->shortcut().isEmpty())
                rows.append({path + text, a->shortcut().toString(QKeySequence::NativeText)});
        }
    };
    for (QAction* top : menuBar()->actions())
        if (top->menu()) {
            QString t = top->text();
            t.remove('&');
            walk(top->menu(), t + " → ");
        }
    return rows;
}

void MainWindow::buildHelpMenu()
{
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    QAction* keys = help->addAction(tr("&Keyboard shortcuts"), this, [this] {
        QDialog d(this);
        d.setWindowTitle(tr("Keyboard shortcuts"));
        auto* table = new QTableWidget(0, 2, &d);
        table->setObjectName("shortcutTable");
        table->setHorizontalHeaderLabels({tr("Command"), tr("Shortcut")});
        table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
        table->horizontalHeader()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
        table->verticalHeader()->hide();
        table->setEditTriggers(QAbstractItemView::NoEditTriggers);
        for (const auto& [what, key] : shortcuts()) {
            const int r = table->rowCount();
            table->insertRow(r);
            table->setItem(r, 0, new QTableWidgetItem(what));
            table->setItem(r, 1, new QTableWidgetItem(key));
        }
        auto* box = new QDialogButtonBox(QDialogButtonBox::Close, &d);
        connect(box, &QDialogButtonBox::rejected, &d, &QDialog::reject);
        auto* v = new QVBoxLayout(&d);
        v->addWidget(table);
        v->addWidget(box);
        d.resize(560, 520);
        d.exec();
    });
    keys->setObjectName("helpShortcuts");
    keys->setShortcut(QKeySequence::HelpContents);
    QAction* paper = help->addAction(tr("The &paper"), this, [this] {
        QMessageBox box(this);
        box.setWindowTitle(tr("The paper"));
        box.setTextFormat(Qt::RichText);
        box.setText(paperReference());
        box.exec();
    });
    paper->setObjectName("helpPaper");
    help->addSeparator();
    QAction* about = help->addAction(tr("&About HBAC Workbench"), this, [this] {
        QMessageBox::about(this, tr("About HBAC Workbench"), aboutText());
    });
    about->setObjectName("helpAbout");
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
}

QString MainWindow::paperReference()
{
    return tr("<p>J. W. Jameson, <i>Reinforcement Control with Hierarchical Backpropagated Adaptive "
              "Critics</i>, 1990.</p>"
              "<p><b>Where to find what</b><br>"
              "Sec. 2: the BAC — action, model and critic networks (Indirect BAC), and the Direct BAC; "
              "eq. 10 (what the critic predicts), eqs. 19, 20, 30 (how the networks learn).<br>"
              "Sec. 3: the cart-pole (eqs. cp1–cp2), the reinforcement (eq. 22), Table 1.<br>"
              "Sec. 4: the two-level BAC with an explicit low-level role (eq. 40, N = 40), "
              "phases I–IV, Table 2.<br>"
              "Sec. 5: Response Induction (eqs. 53, 60, 64 and 70, k1 = .35, k2 = .14), Figure 5.<br>"
              "Sec. 6–7: role identification, automatic phase switching, more levels.</p>"
              "<p>Every parameter's tooltip names the equation or section it comes from; "
              "<b>Lessons</b> walks through the paper.</p>");
}

QString MainWindow::aboutText()
{
    return tr("<h3>HBAC Workbench %1</h3>"
              "<p>Learn and explore hierarchical backpropagated adaptive critics: the single-level "
              "BAC, the two-level BAC with its phases I–IV, and Response Induction, on the "
              "cart-pole of J. W. Jameson's 1990 paper.</p>"
              "<p>Built with Qt %2.</p>")
        .arg(QString::fromLatin1(hbac::kVersion), QString::fromLatin1(qVersion()));
}
