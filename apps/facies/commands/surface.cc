// facies surface FILE.json -o OUT, facies fit-nurbs [MESH] --part face -o face.json (a NURBS
// surface or an implicit scene, as a mesh) and facies voxelize MESH --size N -o grid.nrrd|mesh (the
// distance to a mesh on a grid, or that grid polygonised back into a mesh).
#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/mesh_io.h"
#include "facies/model/hierarchical_surface.h"
#include "facies/model/mesh_voxels.h"
#include "facies/model/nurbs_fit.h"
#include "facies/model/surface_io.h"

namespace facies::cli {
namespace {

struct SurfaceOptions {
  std::string input, output;
  int size = 128;
  bool unsigned_distance = false;
  std::string part = "face";
  std::string count = "16x16";
  double smoothness = 1e-3;
  double refine = 0.0;     // fit-nurbs --refine: 0 for none
  double tolerance = 0.0;  // surface --tolerance: 0 for the file's tessellation
  double shell = 0.9;      // voxelize --shell
};

void RunFitNurbs(const SurfaceOptions& o) {
  if (std::filesystem::path(o.output).extension() != ".json")
    throw Error(o.output + ": a fitted surface is written as JSON (docs/formats.md, \"Surfaces\")");
  CheckNotAnInput(o.output, {o.input});
  NurbsFitOptions options;
  if (std::sscanf(o.count.c_str(), "%dx%d", &options.count_u, &options.count_v) != 2)
    throw Error("--count: expected UxV, got '" + o.count + "'");
  options.smoothness = o.smoothness;
  const Mesh mesh = LoadMeshOrBuiltin(o.input);
  NurbsFitSummary summary;
  const NurbsSurface surface = FitNurbs(mesh, o.part, options, &summary);
  if (o.refine > 0) {
    RefineOptions refine;
    refine.tolerance = o.refine;
    RefineSummary refined;
    const HierarchicalSurface h = RefineFit(surface, mesh, o.part, refine, &refined);
    WriteFileAtomically(o.output, HierarchicalToJson(h, 4 * options.count_u, 4 * options.count_v));
    std::printf("wrote %s (%dx%d bicubic control points + %d overlays of %d offsets; %s)\n",
                o.output.c_str(), options.count_u, options.count_v, refined.overlays,
                refined.offsets, refined.after.BriefReport().c_str());
    return;
  }
  WriteFileAtomically(o.output, NurbsToJson(surface, 4 * options.count_u, 4 * options.count_v));
  std::printf("wrote %s (%dx%d bicubic control points; %s)\n", o.output.c_str(), options.count_u,
              options.count_v, summary.BriefReport().c_str());
}

void RunSurface(const SurfaceOptions& o) {
  MeshFormatForPath(o.output);
  CheckNotAnInput(o.output, {o.input});
  SurfaceReadOptions read;
  if (o.tolerance > 0) read.tolerance = o.tolerance;
  const Mesh mesh = ReadSurface(o.input, read);
  PrintNotes(WriteMesh(mesh, o.output));
  std::printf("wrote %s (%s vertices, %s faces)\n", o.output.c_str(),
              WithThousands(mesh.NumVertices()).c_str(), WithThousands(mesh.NumFaces()).c_str());
}

void RunVoxelize(const SurfaceOptions& o) {
  const bool nrrd = std::filesystem::path(o.output).extension() == ".nrrd";
  if (!nrrd) MeshFormatForPath(o.output);  // or a mesh: the grid polygonised back
  CheckNotAnInput(o.output, {o.input});
  const Mesh mesh = LoadMeshOrBuiltin(o.input);
  const Eigen::Vector3f extent =
      mesh.positions.colwise().maxCoeff() - mesh.positions.colwise().minCoeff();
  MeshVoxelOptions options;
  options.spacing = extent.maxCoeff() / o.size;
  options.signed_distance = !o.unsigned_distance;
  const VoxelGrid grid = VoxelizeMesh(mesh, options);
  if (nrrd) {
    WriteNrrd(grid, o.output);
    std::printf("wrote %s (%d x %d x %d samples every %.4g, %s distance)\n", o.output.c_str(),
                grid.nx, grid.ny, grid.nz, grid.spacing,
                options.signed_distance ? "signed" : "unsigned");
    return;
  }
  // An unsigned distance has no inside: its surface is the shell 0.9 samples around the mesh.
  // The vertices are put back at the exact distance from the mesh.
  VoxelsToMeshOptions back;
  back.signed_distance = options.signed_distance;
  back.shell = o.shell;
  back.refine_to = &mesh;
  const Mesh surface = MeshFromVoxels(grid, back);
  PrintNotes(WriteMesh(surface, o.output));
  std::printf("wrote %s (the %d x %d x %d grid polygonised: %s vertices)\n", o.output.c_str(),
              grid.nx, grid.ny, grid.nz, WithThousands(surface.NumVertices()).c_str());
}

}  // namespace

void AddSurfaceCommands(CLI::App& app) {
  auto s = std::make_shared<SurfaceOptions>();
  CLI::App* surface =
      app.add_subcommand("surface", "Turn a NURBS surface or an implicit scene (JSON) into a mesh");
  surface->add_option("input", s->input, "Surface file (docs/formats.md, \"Surfaces\")")
      ->required();
  surface
      ->add_option("--tolerance", s->tolerance,
                   "NURBS: tessellate adaptively, the mesh within this distance of the surface")
      ->check(FiniteNumber(0.0, limits::kMaxCoordinate, /*exclusive_min=*/true));
  surface->add_option("-o,--output", s->output, "Mesh to write")->required();
  surface->callback([s] { RunSurface(*s); });

  auto v = std::make_shared<SurfaceOptions>();
  CLI::App* voxelize = app.add_subcommand(
      "voxelize", "Sample the distance to a mesh on a grid (NRRD), or polygonise it back");
  voxelize->add_option("input", v->input, "Mesh (default: the built-in head)");
  voxelize->add_option("--size", v->size, "Samples along the mesh's longest side")
      ->check(WholeNumber(4, 500))
      ->capture_default_str();
  voxelize->add_flag("--unsigned", v->unsigned_distance,
                     "Unsigned distance (for meshes that are not closed, as the built-in head)");
  voxelize
      ->add_option("--shell", v->shell,
                   "With --unsigned, back to a mesh: the shell this many samples around the "
                   "surface (under 0.87 thin parts can fall between samples)")
      ->check(FiniteNumber(0.05, 3.0))
      ->capture_default_str();
  voxelize->add_option("-o,--output", v->output, "grid.nrrd, or a mesh (.obj, .ply, .glb)")
      ->required();
  voxelize->callback([v] { RunVoxelize(*v); });

  auto f = std::make_shared<SurfaceOptions>();
  CLI::App* fit = app.add_subcommand(
      "fit-nurbs", "Fit a bicubic B-spline surface to a mesh part through its UV layout");
  fit->add_option("input", f->input, "Mesh with UVs (default: the built-in head)");
  fit->add_option("--part", f->part, "Mesh part ('' for all)")->capture_default_str();
  fit->add_option("--count", f->count, "Control points UxV")->capture_default_str();
  fit->add_option("--smoothness", f->smoothness, "Weight of the control net's bending")
      ->check(FiniteNumber(0.0, 1e6))
      ->capture_default_str();
  fit->add_option("--refine", f->refine,
                  "Add hierarchical overlays (Forsey-Bartels) where a vertex is farther than this "
                  "from the fit (mesh units)")
      ->check(FiniteNumber(0.0, limits::kMaxCoordinate, /*exclusive_min=*/true));
  fit->add_option("-o,--output", f->output, "Surface file (.json)")->required();
  fit->callback([f] { RunFitNurbs(*f); });
}

}  // namespace facies::cli
