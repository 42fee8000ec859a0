#pragma once
// Command lines the workbench hands to a terminal (Run → Copy as command line, and the
// Experiments panel's copy of a sweep).

#include <QRegularExpression>
#include <QString>
#include <QStringList>

/// A word as a POSIX shell reads it: as it is when that is safe, else in single quotes.
inline QString shellWord(const QString& w)
{
    static const QRegularExpression plain("^[A-Za-z0-9_./=+:,@%-]+$");
    if (!w.isEmpty() && plain.match(w).hasMatch())
        return w;
    QString q = w;
    q.replace("'", "'\\''");
    return "'" + q + "'";
}

/// The words, each quoted as needed, joined by spaces.
inline QString shellLine(const QStringList& words)
{
    QStringList quoted;
    for (const QString& w : words)
        quoted << shellWord(w);
    return quoted.join(' ');
}
