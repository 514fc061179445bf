// ugvr scene: the scene `ugvr render` would use with the same options, as scene-file JSON on stdout, for editing.
#include <cstdio>

#include "annotation_options.h"
#include "commands.h"
#include "input_checks.h"
#include "scene_setup.h"
#include "output_files.h"
#include "ugvr/mesh_io.h"
#include "ugvr/paraview_camera.h"
#include "ugvr/scene_writer.h"

namespace ugvr::cli {

void addSceneCommand(CLI::App& app, RenderArgs& a) {
    CLI::App* cmd = app.add_subcommand(
        "scene", "Print the scene `ugvr render` would use (the automatic one, or --scene with the options over it) as JSON");
    cmd->add_option("INPUT", a.input, "mesh file (.vtu or .vtk)")->required();
    cmd->add_option("--scene", a.scene, "scene file to start from (default: the automatic scene)");
    cmd->add_option("--field", a.field, "point or cell array to render");
    cmd->add_option("--camera", a.camera, "ParaView camera file (.pvcc, from ParaView's Save Camera) for the camera");
    cmd->add_option("--width", a.width, "image width in pixels")->check(CLI::Range(1, kMaxImageSide));
    cmd->add_option("--height", a.height, "image height in pixels")->check(CLI::Range(1, kMaxImageSide));
    cmd->add_option("--frames", a.frames, "frames of the orbit")->check(CLI::Range(1, 100000));
    cmd->add_option("--surfaces", a.surfaces, "opaque surfaces: walls, boundary, none, sideset:NAME, or a surface file (.vtp, .stl, .obj)");
    cmd->add_option("--surface-color", a.surfaceColor, "the surfaces' colour: R,G,B in 0..1, or field");
    cmd->add_flag("--surface-edges", a.surfaceEdges, "draw the surfaces' triangle edges over them");
    cmd->add_option("--orbit", a.orbit, "a full turn of the camera about view_up in N frames")->check(CLI::Range(1, 100000));
    cmd->add_option("--pvcc", a.pvcc, "also write the camera as a ParaView camera file (.pvcc: Load Camera in ParaView's camera dialog)");
    cmd->add_flag("--quiet", a.quiet, "do not report the field chosen");
    addSceneOptions(*cmd, a);
    addAnnotationOptions(*cmd, a.annotation);
}

int runScene(const RenderArgs& a) {
    checkInputFile(a.input, "a mesh file");
    if (!a.pvcc.empty()) checkOutputFolder(a.pvcc, "--pvcc");
    Scene scene = sceneBeforeMesh(a);
    const RawGrid grid = readGrid(a.input);
    (void)meshAndScene(a, grid, scene);
    if (!a.pvcc.empty()) writeTextAtomically(a.pvcc, paraViewCameraXml(scene.camera));
    std::fputs(sceneToJson(scene).c_str(), stdout);
    return 0;
}

} // namespace ugvr::cli
