#!/usr/bin/env bash
# The command line as a user meets it: each bad input gives one line naming the file, the
# object and the reason, a non-zero exit, and no output file; good input gives what it says.
# Usage: cli_test.sh VITRUM_BINARY
set -u
vitrum=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

# A triangle buffer: 3 float VEC3 positions (36 bytes), base64.
positions=$(python3 -c "import struct,base64;print(base64.b64encode(struct.pack('<9f',0,0,0,1,0,0,0,1,0)).decode())")
mesh_json='"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,'$positions'"}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]'
cat >"$work/ortho.gltf" <<JSON
{"asset":{"version":"2.0"},$mesh_json,
 "cameras":[{"name":"flat","type":"orthographic","orthographic":{"xmag":1,"ymag":1,"znear":0.1,"zfar":10}}],
 "nodes":[{"mesh":0},{"name":"cam","camera":0}],"scenes":[{"nodes":[0,1]}],"scene":0}
JSON
cat >"$work/good.gltf" <<JSON
{"asset":{"version":"2.0"},$mesh_json,
 "cameras":[{"type":"perspective","perspective":{"yfov":0.8,"znear":0.1}}],
 "nodes":[{"name":"tri","mesh":0},{"name":"cam","camera":0,"translation":[0.3,0.3,2]}],
 "scenes":[{"nodes":[0,1]}],"scene":0}
JSON
mkdir -p "$work/scene"
cat >"$work/scene/escape.gltf" <<JSON
{"asset":{"version":"2.0"},"images":[{"uri":"../secret.png"}],"nodes":[],"scenes":[{"nodes":[]}]}
JSON
printf 'not a glTF at all' >"$work/text.gltf"
printf 'glTF\x02\x00\x00\x00\xff\x00\x00\x00' >"$work/truncated.glb"

# expect_refusal NAME PATTERN ARGS...: exit non-zero, exactly one line on stderr matching
# PATTERN, and no out.png.
expect_refusal() {
    local name=$1 pattern=$2
    shift 2
    rm -f "$work/out.png"
    "$vitrum" "$@" >"$work/stdout" 2>"$work/stderr"
    local rc=$? lines
    lines=$(wc -l <"$work/stderr")
    if [[ $rc -ne 0 && $lines -eq 1 && ! -e "$work/out.png" ]] && grep -qE -- "$pattern" "$work/stderr"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "FAIL $name: exit $rc, $lines lines on stderr, out.png $([[ -e $work/out.png ]] && echo written || echo absent)"
        sed 's/^/    /' "$work/stderr"
    fi
}

# expect_output NAME PATTERN ARGS...: exit 0 and stdout matching PATTERN.
expect_output() {
    local name=$1 pattern=$2
    shift 2
    if "$vitrum" "$@" >"$work/stdout" 2>"$work/stderr" && grep -qE -- "$pattern" "$work/stdout"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "FAIL $name"
        sed 's/^/    /' "$work/stdout" "$work/stderr"
    fi
}

out=(--out "$work/out.png")
expect_refusal "missing file" "^vitrum: error: $work/nope.gltf: .*(no such file|cannot open|does not exist|not found)" render "$work/nope.gltf" "${out[@]}"
expect_refusal "not glTF" "^vitrum: error: $work/text.gltf: .*" render "$work/text.gltf" "${out[@]}"
expect_refusal "truncated glb" "^vitrum: error: $work/truncated.glb: .*" render "$work/truncated.glb" "${out[@]}"
expect_refusal "orthographic camera" "^vitrum: error: $work/ortho.gltf: cameras\[0\] \"flat\": orthographic" render "$work/ortho.gltf" "${out[@]}"
expect_refusal "image leaves the folder" "^vitrum: error: $work/scene/escape.gltf: images\[0\].*\.\./secret.png" render "$work/scene/escape.gltf" "${out[@]}"
expect_refusal "unknown camera" "^vitrum: error: <default>: --camera 'nowhere': no such camera \(cameras: overview, cube, mirror, corner\)" render --camera nowhere "${out[@]}"
expect_refusal "size 0x0" "^vitrum: error: --size '0x0': width and height must be 1 to 16384" render --size 0x0 "${out[@]}"
expect_refusal "size 99999x99999" "^vitrum: error: --size '99999x99999': width and height must be 1 to 16384" render --size 99999x99999 "${out[@]}"
expect_refusal "size not a size" "^vitrum: error: --size 'big': expected WIDTHxHEIGHT" render --size big "${out[@]}"
expect_refusal "unwritable output" "^vitrum: error: $work/no/such/dir/x.png|^vitrum: error: /proc/x.png: " render --size 8x8 --out /proc/x.png
expect_refusal "export to a missing folder" "^vitrum: error: $work/missing/x.glb: " export-default "$work/missing/x.glb"

expect_refusal "portal resolution 0" "^vitrum: error: --portal-res 0: must be 1 to 16384" render --portal-res 0 "${out[@]}"
expect_refusal "unknown refraction mode" "^vitrum: error: --refraction 'bent': expected paper, paper-center, axis, apparent-depth, vertex or none" render --refraction bent "${out[@]}"
expect_refusal "negative depth" "^vitrum: error: --max-depth -1: must be 0 to 64" render --max-depth -1 "${out[@]}"
expect_refusal "bad mapping" "^vitrum: error: --mapping 'grid:0': expected projective or grid:N with N from 1 to 64" render --mapping grid:0 "${out[@]}"
expect_refusal "bad fresnel" "^vitrum: error: --fresnel 'maybe': expected schlick, exact or none" render --fresnel maybe "${out[@]}"

expect_output "render the default scene" "rendered <default>, camera 'overview', 64x48 -> $work/out.png" render --size 64x48 --frames 1 "${out[@]}"
[[ -s "$work/out.png" ]] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL no out.png"; }
expect_output "render a file with its camera" "rendered $work/good.gltf, camera 'cam', 32x32" render "$work/good.gltf" --size 32x32 --frames 1 "${out[@]}"
expect_output "info on the default scene" "7 portals found \(1 mirror, 6 glass\)" info
expect_output "info --views prints the tree" "^  view [0-9]+: reflection of wall_mirror#0 mirrored eye" info --views --camera mirror --max-depth 1
expect_output "render writes the debug views" "wrote [0-9]+ view images to $work/views" render --size 64x48 --frames 1 --max-depth 1 --debug-views "$work/views" "${out[@]}"
expect_output "info --gl" "^renderer: +[^ ]" info --gl
expect_output "export-default" "wrote the default scene to $work/default.glb" export-default "$work/default.glb"
expect_output "info on the exported scene" "7 portals found \(1 mirror, 6 glass\)" info "$work/default.glb"
expect_output "--help lists the commands" "^  export-default +Write" --help
if "$vitrum" bogus >/dev/null 2>&1; then failed=$((failed + 1)); echo "FAIL unknown subcommand exits 0"; else passed=$((passed + 1)); fi

echo "cli: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
