// A line of the exhibit's text on a dark band, shared by the exhibit's captions and the headset
// station's (exhibit_extension.cpp, exhibit_station.cpp).
#pragma once

#include <string>

#include <glm/glm.hpp>

struct ImFont;

namespace vvrt::ui {

// `text` centred at `centre` (display pixels), wrapped at 80 % of the display's width, on a
// rounded dark band so it reads over any picture; `alpha` fades both. Nothing for an empty text
// or no font.
void bandText(ImFont* font, const std::string& text, glm::vec2 centre, float alpha = 1.0f);

}  // namespace vvrt::ui
