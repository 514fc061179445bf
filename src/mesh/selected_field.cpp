// The field of a grid buildTetMesh and meshField take: see selected_field.h.
#include "mesh/selected_field.h"

#include <algorithm>
#include <cmath>

#include "io/io_common.h"
#include "ugvr/error.h"

namespace ugvr::detail {

namespace {

std::string arraysListing(const RawGrid& grid) {
    auto list = [](const std::vector<DataArray>& arrays) {
        std::string s;
        for (const auto& a : arrays) {
            if (!s.empty()) s += ", ";
            s += "'" + a.name + "'";
            if (a.components != 1) s += " (" + std::to_string(a.components) + " components)";
        }
        return s.empty() ? std::string("none") : s;
    };
    return "point data: " + list(grid.pointData) + "; cell data: " + list(grid.cellData);
}

const DataArray* findArray(const std::vector<DataArray>& arrays, const std::string& name) {
    for (const auto& a : arrays) {
        if (a.name == name) return &a;
    }
    return nullptr;
}

} // namespace

SelectedField selectField(const RawGrid& grid, const RawGrid& geometry, const FieldSelection* selection, const std::string& file,
                          std::vector<std::string>& warnings) {
    SelectedField f;
    if (!selection) return f;
    if (selection->name.empty()) {
        // No name: the file's active point scalars, else its first point array, else the same for cell data.
        if (!grid.activePointScalars.empty()) f.array = findArray(grid.pointData, grid.activePointScalars);
        if (!f.array && !grid.pointData.empty()) f.array = &grid.pointData.front();
        if (f.array) {
            f.association = FieldAssociation::Point;
        } else {
            if (!grid.activeCellScalars.empty()) f.array = findArray(grid.cellData, grid.activeCellScalars);
            if (!f.array && !grid.cellData.empty()) f.array = &grid.cellData.front();
            f.association = FieldAssociation::Cell;
        }
        if (!f.array) {
            warnings.push_back(file + ": the grid has no point or cell data arrays: the scalar field is 0 everywhere");
            f.association = FieldAssociation::Point;
            return f;
        }
    } else {
        f.array = findArray(grid.pointData, selection->name);
        f.association = FieldAssociation::Point;
        if (!f.array) {
            f.array = findArray(grid.cellData, selection->name);
            f.association = FieldAssociation::Cell;
        }
        if (!f.array) {
            throw errorInFile(file, "no point or cell data array named '" + selection->name + "'; the file has " +
                                        arraysListing(grid));
        }
    }
    const DataArray& a = *f.array;
    const bool point = f.association == FieldAssociation::Point;
    const std::size_t tuples = point ? geometry.pointCount() : geometry.cellCount();
    const std::string what = std::string(point ? "point" : "cell") + " data array '" + a.name + "'";
    if (a.components < 1 || a.values.size() != tuples * static_cast<std::size_t>(a.components)) {
        throw errorInFile(file, what + " has " + std::to_string(a.values.size()) + " values, expected " +
                                    std::to_string(tuples) + " " + (point ? "points" : "cells") + " x " +
                                    std::to_string(a.components) + " components");
    }
    f.component = selection->component;
    f.keepNaN = selection->keepNaN;
    if (f.component >= a.components) {
        throw errorInFile(file, what + " has " + std::to_string(a.components) + " component" +
                                    (a.components == 1 ? "" : "s") + " (0.." + std::to_string(a.components - 1) +
                                    "): component " + std::to_string(f.component) + " is out of range");
    }
    const auto c = static_cast<std::size_t>(a.components);
    io::resizeLarge(f.values, tuples);
    if (f.component >= 0) {
        for (std::size_t i = 0; i < tuples; ++i) f.values[i] = a.values[i * c + static_cast<std::size_t>(f.component)];
    } else if (c == 1) {
        std::copy(a.values.begin(), a.values.end(), f.values.begin());
    } else {
        for (std::size_t i = 0; i < tuples; ++i) {
            double s = 0;
            for (std::size_t k = 0; k < c; ++k) s += a.values[i * c + k] * a.values[i * c + k];
            f.values[i] = std::sqrt(s);
        }
    }
    return f;
}

[[noreturn]] void nonFinite(const std::string& file, const SelectedField& f, std::size_t tuple, double value) {
    const bool point = f.association == FieldAssociation::Point;
    std::string what = std::string(point ? "point" : "cell") + " data array '" + f.array->name + "'";
    std::string comp;
    if (f.component >= 0) comp = " component " + std::to_string(f.component);
    else if (f.array->components > 1) comp = " (magnitude)";
    throw errorInFile(file, what + ": tuple " + std::to_string(tuple) + " (" + (point ? "point " : "cell ") +
                                std::to_string(tuple) + ")" + comp + " is " + io::formatNumber(value) +
                                ": the rendered field must be finite" +
                                (std::isnan(value) ? std::string(" (--nan-color R,G,B or the scene's \"nan_color\" renders NaN cells in a colour)")
                                                   : std::string()));
}

} // namespace ugvr::detail
