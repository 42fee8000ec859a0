#include "Session.h"
#include "ShellWord.h"

#include <QObject>

#include <algorithm>

void Session::openPreset(const QString& path, const QStringList& given)
{
    presetPath = path;
    loadedAgent = false;
    openPending = true;
    overrides = given;
    edits.clear();
    editStep.clear();
}

void Session::agentLoaded()
{
    presetPath = pendingAgent;
    loadedAgent = true;
    openPending = true;
    overrides.clear();
    pendingAgent.clear();
}

void Session::recordEdit(const QString& key, const QString& value, bool modified, qint64 step)
{
    const QString prefix = key + "=";
    edits.erase(std::remove_if(edits.begin(), edits.end(), [&prefix](const QString& e) { return e.startsWith(prefix); }),
                edits.end());
    if (!value.isEmpty() && modified) {
        edits << prefix + value;
        editStep[key] = step;
    }
}

QString Session::commandLine() const
{
    QStringList words{"hbac-cli", "train"};
    if (loadedAgent) {
        words << "--resume" << presetPath;
    } else {
        words << "--preset" << presetPath << "--seed" << QString::number(seed);
        for (const QString& o : settings())
            words << "--set" << o;
    }
    QString line = shellLine(words);
    // hbac-cli applies every --set from the start; edits made while the run went on are named.
    QStringList late;
    for (const QString& e : edits) {
        const qint64 step = editStep.value(e.section('=', 0, 0), 0);
        if (step > 0)
            late << QObject::tr("%1 at plant step %2").arg(e).arg(step);
    }
    if (!late.isEmpty())
        line += QObject::tr("  # edited during the run (the line applies them from the start): %1").arg(late.join(", "));
    return line;
}
