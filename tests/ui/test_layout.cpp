// The viewer's layout (ui/layout.hpp) for window sizes and UI scales, without a display.
#include "layout.hpp"

#include <gtest/gtest.h>

using namespace staples::ui;

namespace {

Layout layout_for(float width, float height, float scale, bool controls_open = false, bool plots_open = false) {
    LayoutRequest r;
    r.width = width;
    r.height = height;
    r.scale = scale;
    r.controls_open = controls_open;
    r.plots_open = plots_open;
    return make_layout(r);
}

}  // namespace

TEST(Layout, AWideWindowAtScaleOneDocksBothPanelsBesideTheCanvas) {
    const Layout l = layout_for(1920, 1080, 1.0f);
    EXPECT_EQ(l.controls_place, PanelPlace::docked);
    EXPECT_EQ(l.plots_place, PanelPlace::docked);
    EXPECT_FLOAT_EQ(l.canvas.x0, 340.0f);
    EXPECT_FLOAT_EQ(l.canvas.x1, 1920.0f - 360.0f);
    EXPECT_FALSE(l.controls.overlaps(l.canvas));
    EXPECT_FALSE(l.plots.overlaps(l.canvas));
    EXPECT_GE(l.canvas.width() / 1920.0f, min_canvas_share);
}

TEST(Layout, AtScaleTwoIn1920x1080ThePlotsCollapseAndTheCanvasKeepsItsShare) {
    // Both docked would leave the scene 520 px (27%).
    const Layout l = layout_for(1920, 1080, 2.0f);
    EXPECT_EQ(l.controls_place, PanelPlace::docked);
    EXPECT_EQ(l.plots_place, PanelPlace::closed);
    EXPECT_TRUE(l.plots.empty());
    EXPECT_GE(l.canvas.width() / 1920.0f, min_canvas_share);
    const Layout opened = layout_for(1920, 1080, 2.0f, false, true);
    EXPECT_EQ(opened.plots_place, PanelPlace::overlay);
    EXPECT_FLOAT_EQ(opened.canvas.width(), l.canvas.width());  // an overlay does not resize the canvas
    EXPECT_FALSE(opened.plots.overlaps(opened.controls));
}

TEST(Layout, AtScaleTwoIn1280x800BothPanelsCollapseAndOpenOneAtATime) {
    const Layout l = layout_for(1280, 800, 2.0f);
    EXPECT_EQ(l.controls_place, PanelPlace::closed);
    EXPECT_EQ(l.plots_place, PanelPlace::closed);
    EXPECT_FLOAT_EQ(l.canvas.width(), 1280.0f);
    EXPECT_FALSE(l.overlays_fit_together);  // 680 + 720 > 1280
    const Layout both = layout_for(1280, 800, 2.0f, true, true);
    EXPECT_EQ(both.plots_place, PanelPlace::overlay);
    EXPECT_EQ(both.controls_place, PanelPlace::closed);
    EXPECT_FALSE(both.controls.overlaps(both.plots));
    const Layout controls = layout_for(1280, 800, 2.0f, true, false);
    EXPECT_EQ(controls.controls_place, PanelPlace::overlay);
    EXPECT_FLOAT_EQ(controls.controls.width(), 680.0f);
}

TEST(Layout, NoPanelIsWiderThanTheWindowAndTabHidesThemAll) {
    const Layout huge = layout_for(800, 600, 4.0f, true, false);
    EXPECT_LE(huge.controls.width(), 800.0f);
    LayoutRequest r;
    r.width = 1920;
    r.height = 1080;
    r.canvas_only = true;
    const Layout tab = make_layout(r);
    EXPECT_EQ(tab.controls_place, PanelPlace::hidden);
    EXPECT_EQ(tab.plots_place, PanelPlace::hidden);
    EXPECT_FLOAT_EQ(tab.canvas.width(), 1920.0f);
}

TEST(Layout, EveryScaleAndSizeKeepsTheShareAndNoDockedPanelOverlaps) {
    for (float width : {640.0f, 1024.0f, 1280.0f, 1366.0f, 1600.0f, 1920.0f, 2560.0f, 3840.0f})
        for (float scale = 0.5f; scale <= 4.0f; scale += 0.25f)
            for (int open = 0; open < 4; ++open) {
                const Layout l = layout_for(width, 800, scale, open & 1, open & 2);
                EXPECT_GE(l.canvas.width() / width, min_canvas_share) << width << " " << scale;
                EXPECT_FALSE(l.controls.overlaps(l.plots)) << width << " " << scale;
                if (l.controls_place == PanelPlace::docked) {
                    EXPECT_FALSE(l.controls.overlaps(l.canvas));
                }
                if (l.plots_place == PanelPlace::docked) {
                    EXPECT_FALSE(l.plots.overlaps(l.canvas));
                }
                EXPECT_LE(l.controls.x1, width);
                EXPECT_GE(l.plots.x0, 0.0f);
            }
}
