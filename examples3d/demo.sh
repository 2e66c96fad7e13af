#!/usr/bin/env bash
# The main job: cut the femur of Debian's libcgal-demo by 7 planes, reconstruct it, measure it.
set -eu
build=${1:-build}
xsr=$build/bin/xsr
out=$build/demo
mkdir -p "$out"
mesh=$build/data/meshes/femur.off

echo "== femur.off cut by 7 planes spread along it (seed 1)"
$xsr slice "$mesh" --spread 7 --seed 1 -o "$out/femur_sections.json"
$xsr reconstruct "$out/femur_sections.json" -o "$out/femur.off" --resolution 96 --timings
echo "== metrics against the original (docs/metrics.md; section_error in world units)"
$xsr eval "$mesh" "$out/femur.off" --sections "$out/femur_sections.json"

echo "== 2D: the flower cut by eight radial lines"
$xsr reconstruct "docs/2d/flower_sections.json" -o "$out/flower.svg" --reference docs/2d/flower.wkt --quiet
$xsr reconstruct "docs/2d/flower_sections.json" -o "$out/flower.wkt" --quiet
$xsr eval docs/2d/flower.wkt "$out/flower.wkt" --sections docs/2d/flower_sections.json
echo "== the library's one call (examples3d/reconstruct_file.cpp, resolution 64)"
$build/bin/reconstruct_file "$out/femur_sections.json" "$out/femur_api.off" 64
echo "wrote $out/femur.off, $out/femur_api.off and $out/flower.svg"
