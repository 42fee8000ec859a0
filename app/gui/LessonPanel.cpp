#include "LessonPanel.h"

#include <QTextBrowser>
#include <QVBoxLayout>

LessonPanel::LessonPanel(QWidget* parent)
    : QWidget(parent)
    , text_(new QTextBrowser(this))
{
    text_->setObjectName("lessonText");
    text_->setOpenLinks(false);
    auto* v = new QVBoxLayout(this);
    v->setContentsMargins(2, 2, 2, 2);
    v->addWidget(text_);
    render();
}

void LessonPanel::setLesson(const hbac::Lesson& lesson)
{
    lesson_ = lesson;
    render();
}

void LessonPanel::setPhase(const QString& phase)
{
    if (phase == phase_)
        return;
    phase_ = phase;
    render();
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
    if (lesson_.empty()) {
        text_->setHtml(tr("<p>This preset has no lesson.</p><p>Open one from <b>Lessons</b> in the menu "
                          "bar: four runs that walk through the paper, from a single level at 50 Hz "
                          "to Response Induction, with what to watch in each phase.</p>"));
        return;
    }
    const QColor hi = palette().color(QPalette::Highlight);
    const QString hiBg = QString("rgba(%1,%2,%3,0.18)").arg(hi.red()).arg(hi.green()).arg(hi.blue());
    QString html = QString("<h3>%1</h3>").arg(QString::fromStdString(lesson_.title).toHtmlEscaped());
    const hbac::LessonStep* current = lesson_.forPhase(phase_.toStdString());
    auto section = [](const QString& head, const std::string& body) {
        return body.empty() ? QString()
                            : QString("<p><b>%1</b> %2</p>").arg(head, QString::fromStdString(body).toHtmlEscaped());
    };
    for (const hbac::LessonStep& s : lesson_.steps) {
        const bool now = &s == current;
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
            html += QString("<p style='color:gray'>%1</p>").arg(QString::fromStdString(s.watch).toHtmlEscaped());
        }
        html += "</td></tr></table>";
    }
    text_->setHtml(html);
    if (current)
        text_->scrollToAnchor("current");
}
