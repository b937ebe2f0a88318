#!/usr/bin/env bash
# Every kind of glTF/GLB facies writes (and the shipped data/head.glb), checked by the Khronos glTF validator (0 errors and 0
# warnings): the head as GLB and glTF, a posed head, the rig's ARKit blendshapes, a keyframed
# scene with morph targets and baked, speech (also lean: sparse, only the moved targets,
# quantized), a converted mesh, surfaces, and the textured
# personal head that reconstruct_test builds from rendered photos.
# Usage: gltf_outputs.sh FACIES SOURCE_DIR RECONSTRUCT_TEST (run by CTest; the validator from
# tools/gltf-validator).
set -euo pipefail
facies=$1
source_dir=$2
reconstruct_test=$3
validator=$source_dir/tools/gltf-validator
if [ ! -d "$validator/node_modules/gltf-validator" ]; then
  echo "the glTF validator is not installed: npm ci --prefix $validator" >&2
  exit 1
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$facies" head -o head.glb >/dev/null
"$facies" head -o head.gltf >/dev/null
"$facies" pose --emotion happiness=0.8 -o happy.glb >/dev/null
"$facies" rig blendshapes -o arkit.glb >/dev/null
"$facies" animate "$source_dir/examples/scenes/surprise_then_happy.json" -o scene.glb >/dev/null
"$facies" animate "$source_dir/examples/scenes/surprise_then_happy.json" --fps 10 --baked \
  -o baked.glb >/dev/null
"$facies" say "Hello there." -o hello.glb >/dev/null
# Lean outputs: only the moved targets, quantized (KHR_mesh_quantization), as glTF JSON too.
"$facies" say "Hello there." --targets used --quantize -o hello_lean.gltf >/dev/null
"$facies" animate "$source_dir/examples/scenes/surprise_then_happy.json" --targets arkit,used \
  --quantize -o scene_lean.glb >/dev/null
"$facies" convert "$source_dir/data/ict-facekit/generic_neutral_mesh.obj" converted.glb >/dev/null
"$facies" surface "$source_dir/examples/surfaces/bump.json" -o bump.glb >/dev/null
"$facies" surface "$source_dir/examples/surfaces/snowman.json" -o snowman.gltf >/dev/null
FACIES_KEEP_RECONSTRUCTION="$work/reconstruction" "$reconstruct_test" \
  --gtest_filter=ReconstructTest.ATexturedHeadFromRenderedPhotos >/dev/null
node "$validator/validate.mjs" ./*.glb ./*.gltf reconstruction/me.glb "$source_dir/data/head.glb"
