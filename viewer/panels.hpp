#pragma once
// The viewer's Dear ImGui panels: scene and problems, timeline, selected keyframe, speed graph,
// preview and comparison, the help overlay, the status line and the "Save changes?" modal.
// Call between ImGui::NewFrame() and ImGui::Render(); edits go through the document.

#include "app.hpp"

namespace roadloop::viewer {

/// Draws every panel of this frame and applies what the user changed in them.
void drawPanels(App& app);

/// The help text: every key and mouse action, one per line ("key\taction").
const char* helpText();

}  // namespace roadloop::viewer
