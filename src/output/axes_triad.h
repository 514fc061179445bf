#pragma once
// The axes triad: the world's x, y and z axes as arrows from one point in a corner, turned as the camera
// sees them (their lengths shrink as they point towards or away from the eye), labelled X, Y, Z.
#include "output/draw.h"
#include "output/text_renderer.h"
#include "ugvr/view.h"

namespace ugvr {

// The square in the lower left corner that the triad uses in a W x H image.
draw::Rect axesTriadBox(int width, int height);

void drawAxesTriad(Image8& image, const View& view, TextRenderer& text);

} // namespace ugvr
