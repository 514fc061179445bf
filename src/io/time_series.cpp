// Time series (see ugvr/time_series.h): ParaView's .pvd collections (<VTKFile type="Collection"><Collection>
// <DataSet timestep=".." part=".." file=".."/>, files relative to the .pvd), file series and patterns.
#include "ugvr/time_series.h"

#include <fnmatch.h>

#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "io/exodus_reader.h"
#include "io/file_time_steps.h"
#include "io/file_bytes.h"
#include "io/grid_join.h"
#include "io/io_common.h"
#include "ugvr/error.h"

namespace ugvr {

namespace {

namespace fs = std::filesystem;

bool isPattern(const std::string& path) {
    const std::string name = fs::path(path).filename().string();
    return name.find_first_of("*?[") != std::string::npos;
}

// The last run of digits in a file name's stem, for the numerical order of a series (no digits: none).
std::optional<std::string> lastNumber(const std::string& path) {
    const std::string stem = fs::path(path).stem().string();
    const std::size_t end = stem.find_last_of("0123456789");
    if (end == std::string::npos) return std::nullopt;
    std::size_t begin = end;
    while (begin > 0 && stem[begin - 1] >= '0' && stem[begin - 1] <= '9') --begin;
    std::string digits = stem.substr(begin, end - begin + 1);
    digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));  // 007 -> 7, 000 -> 0
    return digits;
}

// flow_9 before flow_10; names without a number after those with one; then by name.
bool numericallyBefore(const std::string& a, const std::string& b) {
    const auto na = lastNumber(a), nb = lastNumber(b);
    if (na && nb && *na != *nb) return na->size() != nb->size() ? na->size() < nb->size() : *na < *nb;
    if (na.has_value() != nb.has_value()) return na.has_value();
    return a < b;
}

std::vector<std::string> matchPattern(const std::string& pattern) {
    const fs::path p(pattern);
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    const std::string name = p.filename().string();
    if (dir.string().find_first_of("*?[") != std::string::npos) {
        throw InputError(pattern + ": only the file name may hold * or ? (not the folders)");
    }
    std::error_code ec;
    std::vector<std::string> files;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string entry = it->path().filename().string();
        if (fnmatch(name.c_str(), entry.c_str(), FNM_PERIOD) == 0 && !it->is_directory()) {
            files.push_back(p.has_parent_path() ? (dir / entry).string() : entry);
        }
    }
    if (ec) throw InputError(pattern + ": cannot list the folder " + dir.string() + ": " + ec.message());
    if (files.empty()) throw InputError(pattern + ": no file matches the pattern");
    return files;
}

bool isCollection(const std::string& path) {
    const io::FileBytes file(path, "a mesh file", io::FileBytes::Reading::part);
    return file.parse([](std::span<const std::uint8_t> bytes) { return io::vtkXmlRootType(bytes) == "Collection"; });
}

TimeSeries readPvd(const std::string& path) {
    const io::FileBytes file(path, "a .pvd collection");
    pugi::xml_document doc;  // (a copy of the bytes)
    const pugi::xml_parse_result r =
        file.parse([&](std::span<const std::uint8_t> bytes) { return doc.load_buffer(bytes.data(), bytes.size()); });
    if (!r) throw errorAtByte(path, static_cast<std::uint64_t>(r.offset), std::string("malformed XML: ") + r.description());
    const pugi::xml_node root = doc.document_element();
    auto at = [&](pugi::xml_node n, const std::string& what) {
        return errorAtByte(path, static_cast<std::uint64_t>(std::max<std::ptrdiff_t>(n.offset_debug(), 0)), what);
    };
    if (std::string_view(root.name()) != "VTKFile" || std::string_view(root.attribute("type").value()) != "Collection") {
        throw at(root, "not a ParaView collection: expected <VTKFile type=\"Collection\">");
    }
    const pugi::xml_node collection = root.child("Collection");
    if (!collection) throw at(root, "<VTKFile type=\"Collection\"> holds no <Collection>");
    const fs::path dir = fs::path(path).parent_path();
    struct Entry {
        double time;
        long part;
        std::size_t order;
        std::string file;
    };
    std::vector<Entry> entries;
    for (pugi::xml_node ds : collection.children("DataSet")) {
        const std::string file = ds.attribute("file").value();
        if (file.empty()) throw at(ds, "<DataSet> " + std::to_string(entries.size()) + " has no file attribute");
        double time = 0;
        if (const auto ts = ds.attribute("timestep"); ts && (!io::parseDouble(ts.value(), time) || !std::isfinite(time))) {
            throw at(ds, "<DataSet> timestep=\"" + std::string(ts.value()) + "\": expected a finite number");
        }
        std::int64_t part = 0;
        if (const auto pa = ds.attribute("part"); pa && !io::parseInt64(pa.value(), part)) {
            throw at(ds, "<DataSet> part=\"" + std::string(pa.value()) + "\": expected an integer");
        }
        const fs::path f(file);
        entries.push_back({time, static_cast<long>(part), entries.size(), (f.is_absolute() ? f : dir / f).string()});
    }
    if (entries.empty()) throw at(collection, "the <Collection> lists no <DataSet file=\"...\">");
    std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
        return a.time != b.time ? a.time < b.time : a.part < b.part;
    });
    TimeSeries series;
    series.origin = path;
    for (const Entry& e : entries) {
        if (series.steps.empty() || series.steps.back().time != e.time) series.steps.push_back({e.time, {}, std::nullopt});
        series.steps.back().parts.push_back(e.file);
    }
    return series;
}

TimeSeries fileSeries(std::vector<std::string> files, const std::string& origin) {
    std::stable_sort(files.begin(), files.end(), numericallyBefore);
    TimeSeries series;
    series.origin = origin;
    for (std::size_t k = 0; k < files.size(); ++k) series.steps.push_back({static_cast<double>(k), {files[k]}, std::nullopt});
    return series;
}

// An Exodus file's steps (one step, or none: the file alone, as any other file).
TimeSeries exodusSeries(const std::string& path) {
    const std::vector<double> times = io::exodusTimes(path);
    if (times.size() < 2) return fileSeries({path}, path);
    TimeSeries series;
    series.origin = path;
    for (std::size_t k = 0; k < times.size(); ++k) series.steps.push_back({times[k], {path}, k});
    return series;
}

std::string arrayNames(const std::vector<DataArray>& arrays) {
    std::string s;
    for (const auto& a : arrays) s += (s.empty() ? "'" : ", '") + a.name + "' (" + std::to_string(a.components) + ")";
    return s.empty() ? "none" : s;
}

bool sameArrays(const std::vector<DataArray>& a, const std::vector<DataArray>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i].name != b[i].name || a[i].components != b[i].components) return false;
    }
    return true;
}

} // namespace

TimeSeries openTimeSeries(const std::vector<std::string>& inputs) {
    if (inputs.empty()) throw InputError("no input file");
    if (inputs.size() == 1) {
        const std::string& in = inputs[0];
        if (isPattern(in) && !fs::exists(in)) return fileSeries(matchPattern(in), in);
        if (isCollection(in)) return readPvd(in);
        if (io::isExodusFile(in)) return exodusSeries(in);
        return fileSeries({in}, in);
    }
    for (const std::string& in : inputs) {
        if (isCollection(in)) throw InputError(in + ": a .pvd collection is a time series of its own: give it alone");
    }
    return fileSeries(inputs, inputs[0]);
}

TimeSeries withFileTimeSteps(TimeSeries series, const ReadOptions& options) {
    if (series.steps.size() != 1 || series.steps[0].parts.size() != 1 || series.steps[0].fileStep) return series;
    const std::string file = series.steps[0].parts[0];
    const io::FileTimeSteps own = io::fileTimeSteps(file, options);
    if (own.times.size() < 2) return series;
    series.steps.clear();
    for (std::size_t k = 0; k < own.times.size(); ++k) series.steps.push_back({own.times[k], {file}, k});
    series.defaultStep = own.defaultStep;
    return series;
}

std::size_t selectTimeStep(const TimeSeries& series, std::optional<double> time, std::optional<std::size_t> index) {
    const std::size_t n = series.steps.size();
    if (index) {
        if (*index >= n) {
            throw InputError(series.origin + ": --time-index " + std::to_string(*index) + ": there " +
                             (n == 1 ? "is 1 time step (index 0)" : "are " + std::to_string(n) + " time steps (0 to " + std::to_string(n - 1) + ")"));
        }
        return *index;
    }
    if (!time) return series.defaultStep < n ? series.defaultStep : 0;
    std::size_t k = 0;
    for (std::size_t i = 1; i < n; ++i) {
        if (std::abs(series.steps[i].time - *time) < std::abs(series.steps[k].time - *time)) k = i;
    }
    return k;
}

RawGrid readTimeStep(const TimeSeries& series, std::size_t k, const ReadOptions& options) {
    const TimeStep& step = series.steps.at(k);
    ReadOptions partOptions = options;
    if (series.steps.size() > 1) partOptions.time.reset(), partOptions.timeIndex.reset();
    if (step.fileStep) partOptions.timeIndex = step.fileStep;
    std::vector<RawGrid> parts;
    for (const std::string& file : step.parts) {
        const std::string where = series.origin + ": step " + std::to_string(k) + ": ";
        bool nested = false;
        try {
            nested = isCollection(file);
            if (!nested) parts.push_back(readGrid(file, partOptions));
        } catch (const InputError& e) {
            if (file == series.origin) throw;  // a single file: its own message says it all
            throw InputError(where + e.what());
        }
        if (nested) throw InputError(where + file + " is a .pvd collection itself");
        const RawGrid& p = parts.back();
        if (parts.size() > 1 && (!sameArrays(p.pointData, parts[0].pointData) || !sameArrays(p.cellData, parts[0].cellData))) {
            throw InputError(series.origin + ": step " + std::to_string(k) + ": part " + file + " has the arrays " +
                             arrayNames(p.pointData) + " / " + arrayNames(p.cellData) + " (point / cell), but " +
                             step.parts[0] + " has " + arrayNames(parts[0].pointData) + " / " + arrayNames(parts[0].cellData) +
                             ": the parts of a step are joined into one grid and need the same arrays");
        }
    }
    if (parts.size() == 1) return std::move(parts[0]);
    RawGrid grid = io::joinGrids(std::move(parts));
    grid.source = series.origin + " (step " + std::to_string(k) + ")";  // the mesh stage's messages name the step
    if (options.mergePoints) io::mergeEqualPoints(grid);
    return grid;
}

std::string describeTimeSeries(const TimeSeries& series) {
    std::string s = "time steps   " + std::to_string(series.steps.size()) + " (" + series.origin + ")\n";
    for (std::size_t k = 0; k < series.steps.size(); ++k) {
        const TimeStep& st = series.steps[k];
        char head[64];
        std::snprintf(head, sizeof head, "  %4zu  t = %-12s ", k, io::formatNumber(st.time).c_str());
        s += head;
        for (std::size_t p = 0; p < st.parts.size(); ++p) s += (p ? ", " : "") + st.parts[p];
        s += "\n";
    }
    return s;
}

} // namespace ugvr
