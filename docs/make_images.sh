#!/usr/bin/env bash
# Renders docs/images/: every example scene (and the default one) in each refraction mode, and
# the paper's grid mapping beside the exact projective one; writes docs/IMAGES.md to show
# them. Run after `make build`: bash docs/make_images.sh
set -euo pipefail
cd "$(dirname "$0")/.."
vitrum=build/apps/vitrum/vitrum
[[ -x $vitrum ]] || { echo "make_images: build first (make build)" >&2; exit 1; }
out=docs/images
page=docs/IMAGES.md
size=400x225
mkdir -p "$out"

# table OPTION VALUES... -- VIEWS...: one table row a view ("scene.glb:camera", an empty scene
# for the default one), one column a value of the render option.
table() {
    local option=$1
    shift
    local values=()
    while [[ $1 != -- ]]; do
        values+=("$1")
        shift
    done
    shift
    local header="| view" rule="|---"
    for value in "${values[@]}"; do
        header="$header | $value"
        rule="$rule|---"
    done
    printf '%s |\n%s|\n' "$header" "$rule" >>"$page"
    for view in "$@"; do
        local scene=${view%%:*} camera=${view##*:}
        local name
        name=$(basename "${scene:-default}" .glb)-$camera
        local row="| $name"
        for value in "${values[@]}"; do
            local file=$name-${value/:/}.png
            echo "make_images: $file"
            $vitrum render $scene --camera "$camera" --size $size --frames 1 "$option" "$value" \
                --out "$out/$file" >/dev/null
            row="$row | ![$name $value](images/$file)"
        done
        echo "$row |" >>"$page"
    done
}

cat >"$page" <<TEXT
# Pictures

Made by \`bash docs/make_images.sh\` ($size, portal images 256², depth 6, llvmpipe).

## Refraction modes

Each row is one view of a scene; each column a refraction mode (\`--refraction\`).

TEXT
table --refraction vertex paper paper-center axis apparent-depth none -- \
    ":cube" ":mirror" "scenes/glass_cube.glb:corner" "scenes/glass_cylinder.glb:front" \
    "scenes/water_pool.glb:above" "scenes/water_pool.glb:under_water" \
    "scenes/facing_mirrors.glb:corridor"

cat >>"$page" <<TEXT

## The paper's grid mapping against projective mapping

\`--mapping grid:1\` interpolates texture coordinates linearly between the corners of the
portal's visible part (the paper's Figures 8 and 11); \`projective\` divides per pixel and is
exact.

TEXT
table --mapping grid:1 grid:4 projective -- \
    ":cube" "scenes/glass_cube.glb:corner" "scenes/facing_mirrors.glb:corridor"

cat >>"$page" <<TEXT

## Layer expressions at k = 8 and k = 2 texture units a pass

Materials shaded by their own expressions (README "Layer expressions"): the gallery's stained
glass (\`base * refraction\`), a tinted mirror under a dirt map and a panel of five units;
the rippled pool's Fresnel-mixed water seen through a scrolling ripple map, with caustics on
its tiles (at time 0); the brushed-metal floor blurred by its roughness map. Each column a
\`--texture-units\`: at 2 the panel is drawn in three passes and the water in two, and the
pictures are the same.

TEXT
table --texture-units 8 2 -- \
    "scenes/layer_gallery.glb:gallery" "scenes/layer_gallery.glb:panel" \
    "scenes/rippled_pool.glb:above" "scenes/rippled_pool.glb:grazing" \
    "scenes/brushed_metal.glb:floor"
cat >>"$page" <<TEXT

## Reflections inside glass: exact with a fallback, or \`axis\` alone

The reflections seen inside a warped view (the glass cube's and the prism's total internal
reflections) are exact where they are worth \`--exact-reflection-min-worth\` of the frame
(0.01 by default), each beside its \`axis\` fallback, which shows where the exact chain has no
path (README "Portals"); the rest are drawn from the \`axis\` camera alone. These views'
reflections are worth 1 to 3 % of the frame: the default draws them exact (last column), and
from 0.03, the default until 2026-12-24, they are \`axis\` (middle column). The first column
is the reference tracer's picture (\`vitrum trace\`).

TEXT
printf '| view | traced | --exact-reflection-min-worth 0.03 (axis here) | default (exact here) |\n|---|---|---|---|\n' \
    >>"$page"
for view in scenes/glass_cube.glb:corner scenes/glass_cube.glb:front scenes/glass_prism.glb:above; do
    scene=${view%%:*} camera=${view##*:}
    name=exact-reflections-$(basename "$scene" .glb)-$camera
    echo "make_images: $name"
    $vitrum trace "$scene" --camera "$camera" --size $size --out "$out/$name-traced.png" >/dev/null
    $vitrum render "$scene" --camera "$camera" --size $size --frames 1 \
        --exact-reflection-min-worth 0.03 --out "$out/$name-axis.png" >/dev/null
    $vitrum render "$scene" --camera "$camera" --size $size --frames 1 \
        --out "$out/$name-default.png" >/dev/null
    echo "| $(basename "$scene" .glb) $camera | ![traced](images/$name-traced.png) |" \
        "![axis](images/$name-axis.png) | ![default](images/$name-default.png) |" >>"$page"
done
echo "make_images: wrote $page"
