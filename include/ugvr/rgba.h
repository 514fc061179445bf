#pragma once
// A pixel's colour: premultiplied colour and opacity.

namespace ugvr {

// A composited stretch of a ray: premultiplied colour and opacity (1 - transmittance). Opacity rather than
// transmittance is kept so that thin, nearly transparent segments keep their relative precision in float.
struct Rgba {
    float r = 0, g = 0, b = 0, a = 0;
};

// front over back, premultiplied.
inline Rgba over(const Rgba& front, const Rgba& back) {
    const float t = 1.0f - front.a;
    return {front.r + t * back.r, front.g + t * back.g, front.b + t * back.b, front.a + t * back.a};
}

} // namespace ugvr
