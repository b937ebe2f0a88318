// The verbs of the facies CLI: each Add*Command registers one subcommand whose callback calls
// the library. Bad input surfaces as facies::Error, which main() turns into one line and exit 1.
#pragma once

#include <CLI/CLI.hpp>

namespace facies::cli {

void AddInfoCommand(CLI::App& app);
void AddConvertCommand(CLI::App& app);
void AddHeadCommand(CLI::App& app);
void AddPoseCommand(CLI::App& app);
void AddRigCommand(CLI::App& app);
void AddAnimateCommand(CLI::App& app);
// track, markers
void AddTrackCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddSheetCommand(CLI::App& app);
void AddSayCommand(CLI::App& app);
void AddVoicesCommand(CLI::App& app);
void AddLiveCommand(CLI::App& app);
// calibrate, triangulate, reconstruct
void AddCaptureCommands(CLI::App& app);
// studio: the web front end (studio/)
void AddStudioCommand(CLI::App& app);
// surface, voxelize
void AddSurfaceCommands(CLI::App& app);

}  // namespace facies::cli
