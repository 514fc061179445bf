#pragma once
// Finds and loads the video encoder module (libugvr_video.so) the first time a video is asked for, once per
// process. Looked for, in order:
//   1. the file $UGVR_VIDEO_MODULE names, when that is set (and only there);
//   2. beside the file that holds libugvr's code (the program, or libugvr.so): the build tree, where the module
//      is built next to the ugvr executable;
//   3. in ugvr/ beside libugvr.so: the installed library (<libdir>/libugvr.so, <libdir>/ugvr/libugvr_video.so);
//   4. in ../<libdir>/ugvr/ from the running program: the installed ugvr (<prefix>/bin/ugvr).
#include <string>

#include "output/video_encoder_abi.h"

namespace ugvr::output {

// The module's functions. Throws InputError naming the places looked in (or why the module found there
// cannot be used). `what` starts the message: the output asked for, e.g. "out.mp4".
const UgvrVideoApi& videoModule(const std::string& what);

} // namespace ugvr::output
