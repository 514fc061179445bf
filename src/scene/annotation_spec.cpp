// The annotation keys' small vocabularies, shared by the scene parser and the command line.
#include <cctype>
#include <cstring>

#include "ugvr/annotation_spec.h"

namespace ugvr {

bool parseLegendPosition(const std::string& text, LegendSpec::Position& out) {
    using P = LegendSpec::Position;
    static const struct {
        const char* name;
        P position;
    } names[] = {{"auto", P::Auto}, {"right", P::Right}, {"left", P::Left}, {"top", P::Top}, {"bottom", P::Bottom}};
    for (const auto& n : names)
        if (text == n.name) {
            out = n.position;
            return true;
        }
    return false;
}

// The format reaches snprintf with one double: anything but exactly one floating-point conversion would read
// arguments that are not there.
std::string checkLabelFormat(const std::string& format) {
    if (format.size() > 64) return "longer than 64 characters";
    int conversions = 0;
    for (std::size_t i = 0; i < format.size(); ++i) {
        if (format[i] != '%') continue;
        if (i + 1 < format.size() && format[i + 1] == '%') {
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        while (j < format.size() && std::strchr("-+ #0", format[j])) ++j;
        while (j < format.size() && std::isdigit(static_cast<unsigned char>(format[j]))) ++j;
        if (j < format.size() && format[j] == '.') {
            ++j;
            while (j < format.size() && std::isdigit(static_cast<unsigned char>(format[j]))) ++j;
        }
        if (j >= format.size() || !std::strchr("eEfFgGaA", format[j]))
            return "'" + format.substr(i, j + 1 - i) + "' is not a conversion of a number (%e, %f, %g with optional flags, width and precision)";
        if (j - i > 8) return "'" + format.substr(i, j + 1 - i) + "': width or precision too large";
        ++conversions;
        i = j;
    }
    if (conversions != 1) return "expected exactly one number conversion such as %.3g, found " + std::to_string(conversions);
    return {};
}

} // namespace ugvr
