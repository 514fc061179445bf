// The annotations of a frame (ugvr/annotate.h): font, legend placement, title and triad.
#include "ugvr/annotate.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "output/axes_triad.h"
#include "output/font_file.h"
#include "output/legend.h"
#include "output/screen_box.h"
#include "output/text_renderer.h"
#include "ugvr/transfer_function.h"

namespace ugvr {
namespace {
// The colour most of the image's edge shows (per channel, the median of its border pixels): the background, or
// the haze a volume that fills the view lays over it.
std::array<int, 3> backdrop(const Image8& frame) {
    std::array<std::vector<int>, 3> values;
    auto add = [&](int x, int y) {
        for (int c = 0; c < 3; ++c) values[c].push_back(frame.pixel(x, y)[c]);
    };
    for (int x = 0; x < frame.width; ++x) add(x, 0), add(x, frame.height - 1);
    for (int y = 1; y + 1 < frame.height; ++y) add(0, y), add(frame.width - 1, y);
    std::array<int, 3> out{};
    for (int c = 0; c < 3; ++c) {
        std::nth_element(values[c].begin(), values[c].begin() + values[c].size() / 2, values[c].end());
        out[c] = values[c][values[c].size() / 2];
    }
    return out;
}

// The pixels the renderer drew on (unlike the backdrop, or not transparent), counted over rectangles through a
// summed-area table.
class RenderedPixels {
public:
    explicit RenderedPixels(const Image8& frame) : w_(frame.width + 1), sums_(std::size_t(w_) * (frame.height + 1)) {
        const std::array<int, 3> bg = backdrop(frame);
        for (int y = 0; y < frame.height; ++y)
            for (int x = 0; x < frame.width; ++x) {
                const unsigned char* p = frame.pixel(x, y);
                bool drawn = frame.channels == 4 && p[3] > kThreshold;
                for (int c = 0; c < 3 && frame.channels == 3; ++c) drawn |= std::abs(p[c] - bg[c]) > kThreshold;
                at(x + 1, y + 1) = drawn + at(x, y + 1) + at(x + 1, y) - at(x, y);
            }
    }
    [[nodiscard]] long long count(const draw::Rect& r) const {
        const int h = static_cast<int>(sums_.size() / w_) - 1;
        const int x0 = std::clamp(r.x0, 0, w_ - 1), x1 = std::clamp(r.x1, 0, w_ - 1);
        const int y0 = std::clamp(r.y0, 0, h), y1 = std::clamp(r.y1, 0, h);
        if (x1 <= x0 || y1 <= y0) return 0;
        return sums_[std::size_t(y1) * w_ + x1] - sums_[std::size_t(y0) * w_ + x1] - sums_[std::size_t(y1) * w_ + x0] + sums_[std::size_t(y0) * w_ + x0];
    }

private:
    static constexpr int kThreshold = 16;  // of 255: faint haze does not count
    long long& at(int x, int y) { return sums_[std::size_t(y) * w_ + x]; }
    int w_;
    std::vector<long long> sums_;
};

// The image title: centred at the top, within the margins where it fits.
struct TitlePlace {
    int px = 0, x = 0, baseline = 0;
    draw::Rect box;
};
TitlePlace placeTitle(const std::string& title, int width, int height, TextRenderer& text) {
    const LegendStyle st = legendStyle(width, height);
    TitlePlace t;
    t.px = std::max(14, static_cast<int>(std::lround(0.045 * std::min(width, height))));
    const TextExtent e = text.measure(title, t.px);
    t.x = (width - e.advance) / 2;
    t.x = std::max(std::min(t.x, width - st.margin - e.advance), std::min(st.margin, t.x));
    t.baseline = st.margin / 2 + e.ascent;
    t.box = e.box().translated(t.x, t.baseline);
    return t;
}
} // namespace

struct Annotator::Impl {
    std::optional<TextRenderer> text;
    std::optional<TransferFunction> tf;  // the scene's, as it is at the first frame
    std::optional<LegendLayout> legend;  // placed on the first frame
    TextRenderer& font(const std::string& file) {
        if (!text) text.emplace(findFont(file));
        return *text;
    }
};

Annotator::Annotator(const AnnotationSpec& spec) : impl_(std::make_unique<Impl>()) {
    if (spec.any()) impl_->font(spec.font);
}

Annotator::~Annotator() = default;

bool Annotator::active() const { return impl_->text.has_value(); }

void Annotator::annotate(Image8& frame, const Scene& scene, const View& view, const Bounds& meshBounds) {
    const AnnotationSpec& spec = scene.annotations;
    if (!spec.any()) return;
    Impl& m = *impl_;
    TextRenderer& text = m.font(spec.font);
    if (!m.tf) m.tf.emplace(scene.transferFunction);
    const draw::Color ink = draw::contrastingColor(scene.background);
    if (spec.legend.enabled && !m.legend) {
        LegendAvoid avoid;
        avoid.meshBox = projectedBox(meshBounds, view);
        if (!spec.title.empty()) avoid.keepOff.push_back(placeTitle(spec.title, frame.width, frame.height, text).box);
        if (spec.axes) avoid.keepOff.push_back(axesTriadBox(frame.width, frame.height));
        const RenderedPixels rendered(frame);
        avoid.rendered = [&](const draw::Rect& r) { return rendered.count(r); };
        const std::string& title = spec.legend.title.empty() ? scene.field : spec.legend.title;
        m.legend = placeLegend(spec.legend, *m.tf, title, frame.width, frame.height, avoid, text);
    }
    if (m.legend) drawLegend(frame, *m.legend, *m.tf, scene.transferFunction.unitDistance, ink, scene.background, text);
    if (!spec.title.empty()) {
        const TitlePlace t = placeTitle(spec.title, frame.width, frame.height, text);
        text.draw(frame, spec.title, t.px, t.x, t.baseline, ink);
    }
    if (spec.axes) drawAxesTriad(frame, view, text);
}

} // namespace ugvr
