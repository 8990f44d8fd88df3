#pragma once
// Where the installed data lives: default configs, scenes, DDS profiles, IDL files.
//
// The layout is the same in an install tree and in the build tree, so no binary bakes in
// a source path:
//   <prefix>/bin/ece_motion_planner_fastdds
//   <prefix>/share/ece/config/<service>/...   default service configs
//   <prefix>/share/ece/scenes/<scene>/        motion-planning scenes
//   <prefix>/share/ece/camera_scenes/         scenes of the simulated camera
//   <prefix>/share/ece/dds/<profile>/         DDS profiles
//   <prefix>/share/ece/idl/*.idl              the IDL (read at run time by the codec)
// The build tree is such a prefix: executables are in build/bin, and configure links
// build/share/ece/... to the source folders.
#include <string>

namespace ece {

// $ECE_DATA_DIR when set, else <folder of the running executable>/../share/ece.
std::string dataDir();
// dataDir() + "/" + relative.
std::string dataPath(const std::string& relative);

}  // namespace ece
