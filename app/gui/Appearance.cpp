#include "Appearance.h"

#include <QApplication>
#include <QSettings>
#include <QStyle>
#include <QStyleFactory>

#include <algorithm>
#include <cmath>

namespace {

/// The dark theme: Fusion's palette with these colours.
QPalette darkPalette(QPalette pal)
{
    const QColor window(45, 45, 48), base(30, 30, 32), text(225, 225, 225);
    pal.setColor(QPalette::Window, window);
    pal.setColor(QPalette::WindowText, text);
    pal.setColor(QPalette::Base, base);
    pal.setColor(QPalette::AlternateBase, window);
    pal.setColor(QPalette::Text, text);
    pal.setColor(QPalette::Button, window);
    pal.setColor(QPalette::ButtonText, text);
    pal.setColor(QPalette::ToolTipBase, window);
    pal.setColor(QPalette::ToolTipText, text);
    pal.setColor(QPalette::PlaceholderText, QColor(140, 140, 140));
    pal.setColor(QPalette::Highlight, QColor(60, 120, 200));
    pal.setColor(QPalette::HighlightedText, Qt::white);
    pal.setColor(QPalette::Mid, QColor(90, 90, 95));
    pal.setColor(QPalette::Light, QColor(70, 70, 75));
    pal.setColor(QPalette::Dark, QColor(20, 20, 22));
    pal.setColor(QPalette::Link, QColor(110, 170, 255));
    pal.setColor(QPalette::Disabled, QPalette::Text, QColor(120, 120, 120));
    pal.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(120, 120, 120));
    pal.setColor(QPalette::Disabled, QPalette::WindowText, QColor(120, 120, 120));
    return pal;
}

} // namespace

Appearance::Appearance()
    : baseFont_(QApplication::font()), systemPalette_(QApplication::palette()), systemStyle_(QApplication::style()->name())
{
}

void Appearance::restoreFont()
{
    applying_ = true;
    QApplication::setFont(baseFont_);
    applying_ = false;
}

QString Appearance::restore()
{
    // Settings are input like any other: a zoom that is not a number in range is the default.
    QSettings settings;
    const double zoom = settings.value("view/zoom", 1.0).toDouble();
    zoom_ = std::isfinite(zoom) ? std::clamp(zoom, 0.5, 3.0) : 1.0;
    presenter_ = settings.value("view/presenter", false).toBool();
    return settings.value("view/theme", "system").toString();
}

void Appearance::setZoom(double zoom)
{
    zoom_ = std::clamp(zoom, 0.5, 3.0);
    if (persist_)
        QSettings().setValue("view/zoom", zoom_);
}

void Appearance::setPresenter(bool on)
{
    presenter_ = on;
    if (persist_)
        QSettings().setValue("view/presenter", on);
}

bool Appearance::setTheme(const QString& theme)
{
    QPalette pal;
    if (theme == "system") {
        if (QApplication::style()->name() != systemStyle_)
            if (QStyle* own = QStyleFactory::create(systemStyle_))
                QApplication::setStyle(own);
        pal = systemPalette_;
    } else if (theme == "light" || theme == "dark") {
        if (QStyle* fusion = QStyleFactory::create("Fusion"))
            QApplication::setStyle(fusion);
        pal = QApplication::style()->standardPalette();
        if (theme == "dark")
            pal = darkPalette(pal);
    } else {
        return false;
    }
    theme_ = theme;
    if (persist_)
        QSettings().setValue("view/theme", theme);
    applying_ = true;
    QApplication::setPalette(pal);
    applying_ = false;
    return true;
}

QFont Appearance::applyFont()
{
    const double s = scale();
    QFont f = baseFont_;
    if (f.pointSizeF() > 0)
        f.setPointSizeF(baseFont_.pointSizeF() * s);
    else
        f.setPixelSize(std::max(6, static_cast<int>(std::lround(baseFont_.pixelSize() * s))));
    applying_ = true;
    QApplication::setFont(f);
    applying_ = false;
    return f;
}

bool Appearance::desktopPaletteChanged()
{
    if (applying_ || theme_ != "system")
        return false;
    systemPalette_ = QApplication::palette();
    return true;
}
