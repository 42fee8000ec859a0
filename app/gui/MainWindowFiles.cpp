// The main window's files: recent files, the preset and lesson catalogue, exports and suggested names.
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

QStringList MainWindow::recentFiles()
{
    // At most kMaxRecent existing files, by absolute path, whatever the settings hold.
    QStringList out;
    const QVariant stored = QSettings().value("recent/files");
    if (stored.typeId() != QMetaType::QStringList && stored.typeId() != QMetaType::QString)
        return out;
    const QStringList all = stored.toStringList();
    for (qsizetype i = 0; i < all.size() && i < 4 * kMaxRecent && out.size() < kMaxRecent; ++i) {
        const QString& f = all[i];
        if (!f.isEmpty() && f.size() < 4096 && QFileInfo(f).isAbsolute() && QFileInfo(f).isFile() && !out.contains(f))
            out << f;
    }
    return out;
}

void MainWindow::addRecent(const QString& path)
{
    if (path.isEmpty())
        return;
    const QString absolute = QFileInfo(path).absoluteFilePath();
    QStringList recent = recentFiles();
    recent.removeAll(absolute);
    recent.prepend(absolute);
    while (recent.size() > kMaxRecent)
        recent.removeLast();
    QSettings().setValue("recent/files", recent);
    fillRecentMenu();
}

void MainWindow::fillRecentMenu()
{
    controls_.recentMenu->clear();
    const QStringList recent = recentFiles();
    for (const QString& f : recent)
        controls_.recentMenu->addAction(QFileInfo(f).fileName(), this, [this, f] { openFile(f, true); })
            ->setToolTip(f);
    controls_.recentMenu->setEnabled(!recent.isEmpty());
}

void MainWindow::fillLessonsMenu()
{
    controls_.lessonsMenu->clear();
    const QDir dir(presetsDirectory() + "/lessons");
    for (const QFileInfo& f : dir.entryInfoList({"*.json"}, QDir::Files, QDir::Name)) {
        const QString path = f.absoluteFilePath();
        QString title = f.completeBaseName();
        try {
            const hbac::Config c = hbac::loadPreset(path.toStdString());
            if (!c.lesson.title.empty())
                title = QString::fromStdString(c.lesson.title);
        } catch (const std::exception&) {
            title += tr(" (does not load)");
        }
        const QString number = f.completeBaseName().section('-', 0, 0);
        if (!number.isEmpty() && number.at(0).isDigit())
            title = tr("Lesson %1: %2").arg(number, title);
        QAction* a = controls_.lessonsMenu->addAction(title, this, [this, path] { openPreset(path, 0, true); });
        a->setToolTip(path);
    }
    if (controls_.lessonsMenu->isEmpty())
        controls_.lessonsMenu->addAction(tr("No lessons found in %1").arg(dir.path()))->setEnabled(false);
}

QString MainWindow::presetsDirectory()
{
    return QString::fromStdString(hbac::findPresetsDirectory(
        QCoreApplication::applicationDirPath().toStdString(), HBAC_SOURCE_PRESETS));
}

void MainWindow::fillPresetsMenu()
{
    controls_.presetsMenu->clear();
    const QDir dir(presetsDirectory());
    for (const QFileInfo& f : dir.entryInfoList({"*.json"}, QDir::Files, QDir::Name)) {
        const QString path = f.absoluteFilePath();
        controls_.presetsMenu->addAction(f.completeBaseName(), this, [this, path] { openPreset(path, 0, true); });
    }
}

QString MainWindow::suggestedAgentPath() const
{
    const QString base = QFileInfo(session_.presetPath).completeBaseName();
    const QString name = session_.loadedAgent ? QString("%1-trial%2.json").arg(base).arg(last_.trialShown())
                                      : QString("%1-seed%2-trial%3.json").arg(base).arg(session_.seed).arg(last_.trialShown());
    const QString folder = QSettings().value("files/last").toString();
    return folder.isEmpty() || !QFileInfo(folder).isDir() ? name : QDir(folder).filePath(name);
}

void MainWindow::exportMetricsInto(const QString& folder, QStringList& files)
{
    const QString metrics = QDir(folder).filePath("metrics.csv");
    client_.callNow(&TrainingWorker::exportMetrics, metrics);
    if (QFile::exists(metrics))
        files << metrics;
    QSettings().setValue("export/folder", folder);
}

QStringList MainWindow::exportAll(const QString& folder, int width, int height)
{
    QString error;
    QStringList files = docks_.plots->exportAll(folder, width, height, &error);
    if (files.isEmpty()) {
        showStatus(tr("Export failed: %1").arg(error), 10000);
        return {};
    }
    const QString frame = QDir(folder).filePath("cart-pole.png");
    if (docks_.view->grab().save(frame, "PNG"))
        files << frame;
    exportMetricsInto(folder, files);
    showStatus(tr("Exported %1 files to %2").arg(files.size()).arg(folder), 6000);
    return files;
}

QStringList MainWindow::exportForPrint(const QString& folder, const TrainingPlots::PrintSize& size)
{
    QString error;
    QStringList files = docks_.plots->exportAllForPrint(folder, size, &error);
    if (files.isEmpty()) {
        showStatus(tr("Export failed: %1").arg(error), 10000);
        return {};
    }
    exportMetricsInto(folder, files);
    showStatus(tr("Exported %1 files for print (%2 × %3 mm, %4 dpi, %5 pt text) to %6")
                                 .arg(files.size())
                                 .arg(size.widthMm, 0, 'f', 0)
                                 .arg(size.heightMm, 0, 'f', 0)
                                 .arg(size.dpi)
                                 .arg(size.fontPt)
                                 .arg(folder),
                             8000);
    return files;
}

bool MainWindow::exportEvents(const QString& path, QString* error) const
{
    if (const QString why = overwritesInput(path, false); !why.isEmpty()) {
        if (error)
            *error = why;
        return false;
    }
    return TrainingPlots::writeBytes(path, (events().join('\n') + '\n').toUtf8(), error);
}
