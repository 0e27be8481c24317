#pragma once
// The viewer's Dear ImGui panels: scene and problems, timeline, selected keyframe, speed graph,
// preview and comparison, the help overlay (keys.hpp's helpText), the status line and the two
// questions ("Save changes?", "Restore unsaved changes?").
// Call between ImGui::NewFrame() and ImGui::Render(); edits go through the document.

#include "app.hpp"

namespace roadloop::viewer {

/// Draws every panel of this frame and applies what the user changed in them.
void drawPanels(App& app);

}  // namespace roadloop::viewer
