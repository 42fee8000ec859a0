#pragma once
// The run the window shows, as its user opened it: the preset or agent file, its seed, the
// settings given with it, the edits made since (each with the plant step it was made at), and
// when it was last saved. It says what the run is as a command line.

#include "hbac/Config.hpp"

#include <nlohmann/json.hpp>

#include <QMap>
#include <QString>
#include <QStringList>

struct Session {
    quint64 seed = 1;
    QString presetPath;
    bool loadedAgent = false; ///< presetPath is an agent file
    /// The parameters of the preset or agent as opened (what the Parameters dock's "modified"
    /// and "revert" refer to); taken at the next load after an open, not at a reset.
    nlohmann::json openedConfig;
    bool openPending = true;
    QStringList overrides; ///< applied on top of the preset of the run
    hbac::Config config;
    QStringList edits; ///< "key=value" of every parameter edited since the preset was opened
    QMap<QString, QString> editBefore; ///< the value of a key before its edit in flight
    QMap<QString, qint64> editStep; ///< the plant step at which each key was last edited
    QString pendingAgent; ///< an agent being loaded; the window shows it once it has loaded
    bool pendingAgentInteractive = false;
    qint64 savedAtStep = 0; ///< steps of the run when it was last saved or loaded
    quint64 savedGeneration = 0;

    /// A preset opened with `given` settings on top: no edits yet.
    void openPreset(const QString& path, const QStringList& given);
    /// The agent file being loaded has loaded: it is the run now, with no settings of its own.
    void agentLoaded();
    /// An edit of `key` applied at plant step `step`: the latest value of a key counts, and a
    /// value back at the preset's (`modified` false) is no edit.
    void recordEdit(const QString& key, const QString& value, bool modified, qint64 step);
    /// What runs on top of the preset: the settings given with it, then the edits.
    QStringList settings() const { return overrides + edits; }
    /// The hbac-cli line that runs what the window runs, the edits made while the run went on
    /// named with their steps after it.
    QString commandLine() const;
};
