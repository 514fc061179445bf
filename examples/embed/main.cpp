// embed_example MESH SCENE.json OUT.png: renders a mesh with a scene file to a PNG through the ugvr library,
// as `ugvr render MESH --scene SCENE.json -o OUT.png` does with its defaults (all hardware threads on image
// bands, the default k-d tree depth, the scene's surfaces), so that both write the same image. Uses only the installed public
// headers. Like ugvr, it reports bad input in one line and exits with status 1.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <thread>

#include <ugvr/error.h>
#include <ugvr/image.h>
#include <ugvr/mesh_io.h>
#include <ugvr/partition.h>
#include <ugvr/renderer.h>
#include <ugvr/scene.h>
#include <ugvr/surface.h>
#include <ugvr/transfer_function.h>
#include <ugvr/view.h>

namespace {

void render(const std::string& meshPath, const std::string& scenePath, const std::string& outPath) {
    // The scene first: a mistake in it is reported before a large mesh is read. loadScene validates it.
    const ugvr::Scene scene = ugvr::loadScene(scenePath);
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "embed_example: warning: %s\n", w.c_str());
    if (scene.field.empty()) throw ugvr::InputError(scenePath + ": no \"field\": the scene must name the array to render");

    // Mesh: read the file (.vtu or .vtk), split its cells into tetrahedra and take the scene's field.
    const ugvr::RawGrid grid = ugvr::readGrid(meshPath);
    const ugvr::TetMesh mesh = ugvr::buildTetMesh(grid, ugvr::FieldSelection{scene.field, scene.component});
    for (const std::string& w : mesh.report.warnings) std::fprintf(stderr, "embed_example: warning: %s\n", w.c_str());

    // Preprocessing, once per mesh: the k-d tree and its cell blocks; the transfer function's pieces.
    const ugvr::Partition partition = ugvr::buildPartition(mesh, ugvr::defaultKdLevels(mesh.tetCount()));
    const ugvr::TransferFunction tf(scene.transferFunction);

    // The renderer starts its threads once; renderFrame could be called again for other views.
    ugvr::RenderOptions options;
    const int hardwareThreads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    ugvr::chooseThreads(hardwareThreads, options.projectors, options.pipeline.mergers);
    options.imageSpace = true;  // every thread takes bands of image rows, as `ugvr render` does by default
    options.pipeline.mergers = 0;
    ugvr::Renderer renderer(partition, tf, options);

    // Opaque surfaces, if the scene asks for them: the mesh's walls or boundary, or a surface file (whose field,
    // when it has none, comes from the volume), drawn with the volume.
    ugvr::SurfaceMesh surfaces;
    using Source = ugvr::SurfacesSpec::Source;
    const Source source = scene.surfaces.source;
    if (source == Source::Walls || source == Source::Boundary) {
        surfaces = ugvr::extractBoundary(mesh, source == Source::Walls ? ugvr::BoundaryFaces::Walls : ugvr::BoundaryFaces::All);
    } else if (source == Source::File) {
        surfaces = ugvr::readSurface(scene.surfaces.file, ugvr::FieldSelection{scene.field, -1});
        if (scene.surfaces.colorByField && !surfaces.hasField()) ugvr::sampleVolumeField(mesh, surfaces);
    }
    if (source != Source::None) renderer.setSurfaces(&surfaces, scene.surfaces);

    // One frame of the scene's camera (an orbit's or a camera path's later frames would come from
    // ugvr::frameCamera, ugvr/camera_path.h).
    const ugvr::View view = ugvr::makeView(scene.camera, scene.width, scene.height);
    ugvr::FrameStats stats;
    const ugvr::Image image = renderer.renderFrame(view, &stats);
    ugvr::writePng(outPath, image, scene.background);
    std::printf("embed_example: %s: %zu tetrahedra, %dx%d, %.1f ms -> %s\n", meshPath.c_str(), mesh.tetCount(),
                scene.width, scene.height, stats.ms, outPath.c_str());
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s MESH SCENE.json OUT.png\n"
                             "Renders MESH (.vtu or .vtk) with the scene file's camera and transfer function to OUT.png.\n",
                     argc > 0 ? argv[0] : "embed_example");
        return 1;
    }
    try {
        render(argv[1], argv[2], argv[3]);
        return 0;
    } catch (const ugvr::InputError& e) {  // a file, the scene or the mesh: the message names it
        std::fprintf(stderr, "embed_example: error: %s\n", e.what());
    } catch (const ugvr::UsageError& e) {
        std::fprintf(stderr, "embed_example: %s\n", e.what());
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "embed_example: error: out of memory\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "embed_example: error: %s\n", e.what());
    }
    return 1;
}
