#pragma once
// How the workbench looks, application-wide: the text's zoom, presenter mode (larger text and
// thicker lines, for a projector) and the theme (the desktop's palette and style, or Fusion light
// or dark), remembered in the settings unless told not to. It sets the application's font and
// palette; the window applies the rest to its docks and arranges them for presenter mode.

#include <QFont>
#include <QPalette>
#include <QString>

class Appearance {
public:
    /// Takes the application's font, palette and style as the desktop's.
    Appearance();
    /// Puts the application's font back as it was (the window does as it closes): a window made
    /// later starts from the desktop's size, not from this one's zoom.
    void restoreFont();

    /// Zoom and presenter mode as the settings remember them (a zoom that is not a number in
    /// range: 1); the theme they remember, for setTheme.
    QString restore();

    double zoom() const { return zoom_; }
    bool presenter() const { return presenter_; }
    QString theme() const { return theme_; }
    /// The text's scale: zoom times presenter mode's factor.
    double scale() const { return zoom_ * (presenter_ ? kPresenterText : 1.0); }
    /// The lines' scale: in presenter mode thicker than the text.
    double lineScale() const { return presenter_ ? kPresenterLines * zoom_ : zoom_; }

    /// Clamped to [0.5, 3].
    void setZoom(double zoom);
    void setPresenter(bool on);
    /// "system", "light" or "dark" (false, and nothing changed, for another name): the
    /// application's style and palette.
    bool setTheme(const QString& theme);
    /// Whether zoom, presenter mode and theme are written to the settings (scripted runs: not).
    void setPersist(bool on) { persist_ = on; }

    /// The application's font at scale(), set application-wide; returns it.
    QFont applyFont();
    /// An ApplicationPaletteChange reached the window: true when it was the desktop's while the
    /// theme is "system" (its palette is then taken as the system's, to be applied); false when
    /// it was this object's own, or the theme is light or dark (which do not follow the desktop).
    bool desktopPaletteChanged();

    static constexpr double kPresenterText = 1.6;
    static constexpr double kPresenterLines = 1.8;

private:
    QFont baseFont_;
    QPalette systemPalette_;
    QString systemStyle_;
    double zoom_ = 1.0;
    bool presenter_ = false;
    QString theme_ = "system";
    bool persist_ = true;
    bool applying_ = false;
};
