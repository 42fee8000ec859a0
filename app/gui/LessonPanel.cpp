#include "LessonPanel.h"
#include "Snapshot.h"

#include <QLabel>
#include <QEvent>
#include <QRegularExpression>
#include <QTextDocument>
#include <QTextBrowser>
#include <QVBoxLayout>

QString LessonPanel::mathHtml(const QString& text)
{
    // Preset keys (bac2.gamma, phases.plan_range) and numbers (0.95) stay as written.
    static const QRegularExpression keyLike(R"((?<![\w.])[A-Za-z0-9]\w*(?:\.\w+)+)");
    QStringList kept;
    QString s = text;
    QString out;
    qsizetype at = 0;
    for (auto it = keyLike.globalMatch(s); it.hasNext();) {
        const auto m = it.next();
        out += s.mid(at, m.capturedStart() - at) + QString("\x01%1\x02").arg(kept.size());
        kept << m.captured();
        at = m.capturedEnd();
    }
    out += s.mid(at);
    s = out.toHtmlEscaped();
    struct Rule {
        QRegularExpression from;
        QString to;
    };
    static const Rule rules[] = {
        {QRegularExpression(R"(\bsum over (\w+) of\b)"), QStringLiteral("\u03a3<sub>\\1</sub>")},
        {QRegularExpression(R"(\bdp/dY_(\w+))"), QStringLiteral("\u2202p/\u2202Y_\\1")},
        {QRegularExpression(R"(\br_hat\b)"), QStringLiteral("r\u0302")},
        {QRegularExpression(R"(\bsqrt\()"), QStringLiteral("\u221a(")},
        {QRegularExpression(R"((?<![A-Za-z])gamma(?![A-Za-z]))"), QStringLiteral("\u03b3")},
        {QRegularExpression(R"((?<![A-Za-z])delta(?![A-Za-z]))"), QStringLiteral("\u03b4")},
        {QRegularExpression(R"((?<![A-Za-z])Delta(?![A-Za-z]))"), QStringLiteral("\u0394")},
        {QRegularExpression(R"((?<![A-Za-z])theta(?![A-Za-z]))"), QStringLiteral("\u03b8")},
        {QRegularExpression(R"((?<![A-Za-z])eta(?![A-Za-z]))"), QStringLiteral("\u03b7")},
        {QRegularExpression(R"((?<![A-Za-z])mu(?![A-Za-z]))"), QStringLiteral("\u03bc")},
        {QRegularExpression(R"((?<![A-Za-z])tau(?![A-Za-z]))"), QStringLiteral("\u03c4")},
        {QRegularExpression(R"((?<![A-Za-z])lambda(?![A-Za-z]))"), QStringLiteral("\u03bb")},
        {QRegularExpression(R"((?<![A-Za-z])Phi(?![A-Za-z]))"), QStringLiteral("\u03a6")},
        {QRegularExpression(R"((?<![A-Za-z])Gamma(?![A-Za-z]))"), QStringLiteral("\u0393")},
        {QRegularExpression(R"(\bk([12])\b)"), QStringLiteral("k<sub>\\1</sub>")},
        // x_(t+1) and x_t: subscripts; a^(b) and a^b: superscripts.
        {QRegularExpression(R"(_\(([^()]*)\))"), QStringLiteral("<sub>\\1</sub>")},
        {QRegularExpression(R"((?<=[\w\x{3b3}\x{3b4}\x{3b8}\x{3b7}\x{3bc}\x{3c4}\x{3bb}\x{302}])_([A-Za-z0-9]+))"), QStringLiteral("<sub>\\1</sub>")},
        {QRegularExpression(R"(\^\(([^()]*)\))"), QStringLiteral("<sup>\\1</sup>")},
        {QRegularExpression(R"(\^([A-Za-z0-9]+))"), QStringLiteral("<sup>\\1</sup>")},
        // A minus sign, not a hyphen, between terms and before a term.
        {QRegularExpression(R"( - )"), QStringLiteral(" \u2212 ")},
        {QRegularExpression(R"(\(-)"), QStringLiteral("(\u2212")},
    };
    for (const Rule& r : rules)
        s.replace(r.from, r.to);
    for (int i = 0; i < kept.size(); ++i)
        s.replace(QString("\x01%1\x02").arg(i), kept[i].toHtmlEscaped());
    return s;
}

LessonPanel::LessonPanel(QWidget* parent)
    : QWidget(parent)
    , title_(new QLabel(this))
    , text_(new QTextBrowser(this))
{
    text_->setObjectName("lessonText");
    text_->setOpenLinks(false);
    title_->setObjectName("lessonTitle");
    title_->setWordWrap(true);
    title_->setMargin(4);
    fitTitle();
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(2, 2, 2, 2);
    v->setSpacing(2);
    v->addWidget(title_);
    v->addWidget(text_, 1);
    render();
}

void LessonPanel::setLesson(const hbac::Lesson& lesson)
{
    lesson_ = lesson;
    shownPhase_.clear(); // the next snapshot names the phase and the run's phases again
    render();
}

void LessonPanel::showSnapshot(const Snapshot& s)
{
    const QString name = s.phaseName();
    if (name != shownPhase_) {
        shownPhase_ = name;
        setPhase(name);
        QStringList names;
        for (const auto& p : s.phases)
            names << QString::fromStdString(p.name);
        setRunPhases(names);
    }
    setFinished(s.finished);
}

void LessonPanel::setPhase(const QString& phase)
{
    if (phase == phase_)
        return;
    phase_ = phase;
    render();
}

void LessonPanel::setFinished(bool finished)
{
    if (finished == finished_)
        return;
    finished_ = finished;
    render();
}

void LessonPanel::setRunPhases(const QStringList& phases)
{
    if (phases == runPhases_)
        return;
    runPhases_ = phases;
    render();
}

QString LessonPanel::mismatch() const
{
    if (lesson_.empty() || runPhases_.isEmpty())
        return {};
    QStringList notes;
    for (const hbac::LessonStep& s : lesson_.steps)
        if (!runPhases_.contains(QString::fromStdString(s.phase)))
            notes << tr("This lesson has a step for phase %1, which this run does not have.")
                         .arg(QString::fromStdString(s.phase));
    for (const QString& p : runPhases_)
        if (!lesson_.forPhase(p.toStdString()))
            notes << tr("The lesson says nothing about phase %1 of this run.").arg(p);
    return notes.join(' ');
}

QString LessonPanel::currentStepText() const
{
    const hbac::LessonStep* s = lesson_.forPhase(phase_.toStdString());
    if (!s)
        return {};
    return QString::fromStdString(s->watch + "\n" + s->equation + "\n" + s->next);
}

void LessonPanel::render()
{
    title_->setVisible(!lesson_.empty());
    if (lesson_.empty()) {
        text_->setHtml(tr("<p>This preset has no lesson.</p><p>Open one from <b>Lessons</b> in the menu "
                          "bar: four runs that walk through the paper, from a single level at 50 Hz "
                          "to Response Induction, with what to watch in each phase.</p>"));
        return;
    }
    const QColor hi = palette().color(QPalette::Highlight);
    const QString hiBg = QString("rgba(%1,%2,%3,0.18)").arg(hi.red()).arg(hi.green()).arg(hi.blue());
    title_->setText(QString::fromStdString(lesson_.title));
    QString html;
    const QString warn = mismatch();
    if (!warn.isEmpty())
        html += QString("<p style='color:#c0392b'><b>%1</b></p>").arg(warn.toHtmlEscaped());
    if (finished_)
        html += tr("<p><i>The run has ended. Reset (Ctrl+R) to watch it again, or change a parameter "
                   "first.</i></p>");
    const hbac::LessonStep* current = finished_ ? nullptr : lesson_.forPhase(phase_.toStdString());
    auto section = [](const QString& head, const std::string& body) {
        return body.empty() ? QString()
                            : QString("<p><b>%1</b> %2</p>").arg(head, mathHtml(QString::fromStdString(body)));
    };
    for (const hbac::LessonStep& s : lesson_.steps) {
        const bool now = &s == current;
        // Presenting: the running step alone, or the last one once the run has ended.
        if (presenting_ && (current ? !now : &s != &lesson_.steps.back()))
            continue;
        const QString name = s.phase == "learning" ? tr("Learning") : tr("Phase %1").arg(QString::fromStdString(s.phase));
        html += now ? QString("<table width='100%' cellpadding='6' style='background-color:%1'><tr><td>").arg(hiBg)
                    : QString("<table width='100%' cellpadding='6'><tr><td>");
        html += QString("<h4>%1%2%3</h4>").arg(now ? QStringLiteral("<a name='current'></a>") : QString(), name,
                                             now ? tr(" — running now") : QString());
        if (now || !current) {
            html += section(tr("Watch:"), s.watch);
            html += section(tr("The equation:"), s.equation);
            html += section(tr("Try next:"), s.next);
        } else {
            html += QString("<p style='color:gray'>%1</p>").arg(mathHtml(QString::fromStdString(s.watch)));
        }
        html += "</td></tr></table>";
    }
    text_->setHtml(html);
    if (current)
        text_->scrollToAnchor("current");
    fitText();
}

void LessonPanel::setPresenting(bool on)
{
    if (on == presenting_)
        return;
    presenting_ = on;
    text_->setVerticalScrollBarPolicy(on ? Qt::ScrollBarAlwaysOff : Qt::ScrollBarAsNeeded);
    render();
}

void LessonPanel::resizeEvent(QResizeEvent* e)
{
    QWidget::resizeEvent(e);
    fitText();
}

void LessonPanel::changeEvent(QEvent* e)
{
    QWidget::changeEvent(e);
    if (e->type() == QEvent::FontChange) {
        fitTitle();
        fitText();
    }
}

void LessonPanel::fitTitle()
{
    // Bold and 15 % larger than the panel's text, whatever its size (zoom, presenter mode).
    QFont f = font();
    f.setBold(true);
    f.setPointSizeF(f.pointSizeF() * 1.15);
    title_->setFont(f);
}

void LessonPanel::fitText()
{
    if (fitting_)
        return;
    fitting_ = true;
    // The panel's own font, shrunk in steps of 5 % while presenting and the step does not fit
    // the browser's height (never below the size of the normal layout's text, 1/1.6 of it).
    QFont f = font();
    const double base = f.pointSizeF();
    double scale = 1.0;
    QTextDocument* doc = text_->document();
    for (;; scale -= 0.05) {
        f.setPointSizeF(base * scale);
        doc->setDefaultFont(f);
        doc->setTextWidth(text_->viewport()->width());
        if (!presenting_ || scale <= 0.65 || doc->size().height() <= text_->viewport()->height())
            break;
    }
    textScale_ = scale;
    fitting_ = false;
}
