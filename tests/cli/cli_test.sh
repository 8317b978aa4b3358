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

# Python helps the checks; under the sanitizer build the environment preloads ASan, whose leak
# checker would fail python3 itself, so it runs without the preload. (A command, not a shell
# function: a function in a pipeline runs in a forked, preloaded bash that LSan would fail.)
py=(env -u LD_PRELOAD python3)

# A triangle buffer: 3 float VEC3 positions (36 bytes), base64.
positions=$("${py[@]}" -c "import struct,base64;print(base64.b64encode(struct.pack('<9f',0,0,0,1,0,0,0,1,0)).decode())")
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

# Images for compare: b is a plus 5 codes in every channel (PSNR 20 log10(255/5) = 34.15 dB),
# c differs from a only right of x = 16, which the mask leaves out; points on a plane at 1 cm
# a pixel, drawn shifted by (3, -2) px (geometric error 3.606 px).
"${py[@]}" - "$work" <<'PY'
import struct, sys, zlib
work = sys.argv[1]
def png(name, w, h, colour):
    rows = b''.join(b'\0' + b''.join(bytes(colour(x, y)) for x in range(w)) for y in range(h))
    chunk = lambda kind, data: (struct.pack('>I', len(data)) + kind + data +
                                struct.pack('>I', zlib.crc32(kind + data)))
    header = struct.pack('>IIBBBBB', w, h, 8, 6, 0, 0, 0)
    open(f'{work}/{name}', 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', header) +
                                      chunk(b'IDAT', zlib.compress(rows)) + chunk(b'IEND', b''))
def pfm(name, w, h, du, dv):
    rows = [struct.pack(f'<{3 * w}f', *[c for u in range(w)
                                       for c in ((u - du) * 0.01, (v - dv) * 0.01, 0.0)])
            for v in range(h)]
    open(f'{work}/{name}', 'wb').write(b'PF\n%d %d\n-1.0\n' % (w, h) + b''.join(reversed(rows)))
png('a.png', 32, 24, lambda x, y: (100 + x, 80 + y, 60, 255))
png('b.png', 32, 24, lambda x, y: (105 + x, 85 + y, 65, 255))
png('c.png', 32, 24, lambda x, y: (100 + x, 80 + y, 60 if x < 16 else 200, 255))
png('mask.png', 32, 24, lambda x, y: (255 if x < 16 else 0, 0, 0, 255))
png('small.png', 16, 16, lambda x, y: (0, 0, 0, 255))
pfm('truth.pfm', 32, 24, 0, 0)
pfm('drawn.pfm', 32, 24, 3, -2)
open(f'{work}/short.pfm', 'wb').write(b'PF\n32 24\n-1.0\n' + bytes(12))
PY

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
expect_refusal "unwritable output" "^vitrum: error: (--out )?/proc/x.png: " render --size 8x8 --out /proc/x.png

expect_refusal "portal resolution 0" "^vitrum: error: --portal-res '0': must be 1 to 16384" render --portal-res 0 "${out[@]}"
expect_refusal "portal resolution not a number" "^vitrum: error: --portal-res 'big': expected adaptive or a number N" render --portal-res big "${out[@]}"
expect_refusal "pixel budget 0" "^vitrum: error: --max-portal-pixels 0: must be 1 to 17179869184 \(for no portal views: max views 0\)" render --max-portal-pixels 0 "${out[@]}"
expect_refusal "pixel budget negative" "^vitrum: error: --max-portal-pixels -5: must be 1 to " render --max-portal-pixels -5 "${out[@]}"
expect_refusal "texels per pixel NaN" "^vitrum: error: --texels-per-pixel nan: must be 0.0625 to 16" render --texels-per-pixel nan "${out[@]}"
expect_refusal "texels per pixel 0" "^vitrum: error: --texels-per-pixel 0: must be 0.0625 to 16" render --texels-per-pixel 0 "${out[@]}"
expect_refusal "exact reflection min worth 2" "^vitrum: error: --exact-reflection-min-worth 2: must be 0 to 1 \(a share of the frame.s pixels\)" render --exact-reflection-min-worth 2 "${out[@]}"
expect_refusal "a negative range is refused" "^vitrum: error: --range -2: must be above 0 metres \(0: no range\)" render --range -2 "${out[@]}"
expect_refusal "unknown range fallback" "^vitrum: error: --range-fallback 'grey': expected latest or transparent" render --range-fallback grey "${out[@]}"
expect_refusal "unknown cut fallback" "^vitrum: error: --cut-fallback 'white': expected black, nearest or latest" render --cut-fallback white "${out[@]}"
# The parser's own errors: one line in vitrum's form, exit 1, like every other refusal.
expect_refusal "unknown option" "^vitrum: error: The following argument was not expected: --nonsense \(vitrum --help" render --nonsense "${out[@]}"
expect_refusal "option without its value" "^vitrum: error: .*--size.*\(vitrum --help" render --size
expect_refusal "unknown command" "^vitrum: error: 'paint' is not a command; the commands are .*render" paint
expect_refusal "value of the wrong type" "^vitrum: error: .*--frames.*\(vitrum --help" bench table1 --frames many
for args in "render --nonsense" "bench table1 --frames many"; do
    # shellcheck disable=SC2086 # the words are the arguments
    "$vitrum" $args >/dev/null 2>&1
    rc=$?
    if [[ $rc -eq 1 ]]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL exit code of '$args': $rc, not 1"; fi
done
# Layer expressions (README "Layer expressions"): a triangle whose material mixes two textures
# of one 1x1 image.
"${py[@]}" - "$work" <<'PY'
import base64, json, struct, sys, zlib
work = sys.argv[1]
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 1, 1, 8, 2, 0, 0, 0)) +
       chunk(b"IDAT", zlib.compress(b"\x00\x80\x40\x20")) + chunk(b"IEND", b""))
positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<6f", 0, 0, 1, 0, 0, 1)
def scene(layers):
    return {"asset": {"version": "2.0"},
            "buffers": [{"byteLength": len(positions), "uri": "data:application/octet-stream;base64," +
                         base64.b64encode(positions).decode()}],
            "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                           "min": [0, 0, 0], "max": [1, 1, 0]},
                          {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
            "images": [{"uri": "data:image/png;base64," + base64.b64encode(png).decode()}],
            "textures": [{"source": 0}, {"source": 0}],
            "materials": [{"name": "tile", "extras": {"vitrum": {"layers": layers}}}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
            "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}],
            "nodes": [{"name": "tri", "mesh": 0}, {"name": "cam", "camera": 0, "translation": [0.3, 0.3, 2]}],
            "scenes": [{"nodes": [0, 1]}], "scene": 0}
for name, layers in [("layered", "(texture(0) + texture(1)) * (lighting + 0.5 * texture(1))"),
                     ("misspelt", "base * lightning"),
                     ("eq4", "(texture(0) + texture(1)) * (texture(0) - texture(1))")]:
    json.dump(scene(layers), open(f"{work}/{name}.gltf", "w"))
PY
expect_output "a layered material renders" "^rendered $work/layered.gltf" render "$work/layered.gltf" --size 64x48 --frames 1 "${out[@]}"
expect_output "split into passes of one unit" "^rendered $work/layered.gltf" render "$work/layered.gltf" --size 64x48 --frames 1 --texture-units 1 "${out[@]}"
expect_refusal "a misspelt layer" "^vitrum: error: $work/misspelt.gltf: materials\[0\] \"tile\": extras.vitrum.layers, column 8: unknown layer 'lightning' \(layers: base," render "$work/misspelt.gltf" "${out[@]}"
expect_refusal "a split blending cannot form (Eq. 4)" "^vitrum: error: $work/eq4.gltf: material 'tile': extras.vitrum.layers, column 27: '\*' joins terms that each need passes of their own \(2 and 2 texture units, 1 a pass\)" render "$work/eq4.gltf" --texture-units 1 "${out[@]}"
expect_refusal "texture units out of range" "^vitrum: error: --texture-units 300: must be 1 to 256, or 0 for all this GL has$" render --texture-units 300 "${out[@]}"
expect_refusal "more texture units than this GL has" "^vitrum: error: texture units 250: this GL allows 1 to [0-9]+ a pass \(GL_MAX_TEXTURE_IMAGE_UNITS [0-9]+, less the 12 vitrum keeps\)$" render --texture-units 250 "${out[@]}"
expect_refusal "a negative time" "^vitrum: error: --time -1: must be 0 to 1000000 seconds$" render --time -1 "${out[@]}"
# Outputs are checked before the scene is read: nothing is rendered, nothing left behind.
mkdir -p "$work/a_folder"
touch "$work/a_file"
expect_refusal "an empty --out" "^vitrum: error: --out '': names no file$" render --out ""
expect_refusal "--out names a folder" "^vitrum: error: --out $work/a_folder: is a folder, not a file$" render --out "$work/a_folder"
expect_refusal "a file where the mask's folder would be" "^vitrum: error: --mask-out $work/a_file/mask.png: cannot make the folder $work/a_file \(" render --mask-out "$work/a_file/mask.png" "${out[@]}"
expect_refusal "a file where the views' folder would be" "^vitrum: error: --debug-views $work/a_file/views: cannot make the folder $work/a_file/views \(" render --debug-views "$work/a_file/views" "${out[@]}"
expect_refusal "trace checks its outputs too" "^vitrum: error: --points-out $work/a_folder: is a folder, not a file$" trace --points-out "$work/a_folder" "${out[@]}"
expect_output "export-default makes its folder as render does" "^wrote the default scene to $work/new/sub/room.glb" export-default "$work/new/sub/room.glb"
expect_refusal "export-default onto a folder" "^vitrum: error: export-default $work/a_folder: is a folder, not a file$" export-default "$work/a_folder"
expect_refusal "cache error NaN" "^vitrum: error: --cache-error nan: must be 0 to 1000 pixels" render --cache-error nan "${out[@]}"
expect_refusal "unknown refraction mode" "^vitrum: error: --refraction 'bent': expected paper, paper-center, axis, apparent-depth, vertex or none" render --refraction bent "${out[@]}"
expect_refusal "negative depth" "^vitrum: error: --max-depth -1: must be 0 to 64" render --max-depth -1 "${out[@]}"
expect_refusal "bad mapping" "^vitrum: error: --mapping 'grid:0': N must be 1 to 64" render --mapping grid:0 "${out[@]}"
expect_refusal "not a mapping" "^vitrum: error: --mapping 'grid': expected projective or grid:N" render --mapping grid "${out[@]}"
expect_refusal "too many views" "^vitrum: error: --max-views 100001: must be 0 to 100000" render --max-views 100001 "${out[@]}"
expect_refusal "bench size" "^vitrum: error: --size '0x9': width and height must be 1 to 16384" bench table1 --size 0x9
expect_refusal "bad fresnel" "^vitrum: error: --fresnel 'maybe': expected schlick, exact or none" render --fresnel maybe "${out[@]}"

diff=(--diff "$work/out.png")
expect_refusal "compare different sizes" "^vitrum: error: $work/small.png is 16x16 but $work/a.png is 32x24: the images must be the same size" compare "$work/a.png" "$work/small.png" "${diff[@]}"
expect_refusal "compare a missing file" "^vitrum: error: $work/nope.png: cannot open \(No such file or directory\)" compare "$work/a.png" "$work/nope.png" "${diff[@]}"
expect_refusal "compare a wrong-size mask" "^vitrum: error: $work/small.png: the mask is 16x16 but the images are 32x24" compare "$work/a.png" "$work/b.png" --mask "$work/small.png" "${diff[@]}"
expect_refusal "compare a truncated PFM" "^vitrum: error: $work/short.pfm: truncated: 32x24 pixels need 9216 bytes" compare "$work/a.png" "$work/b.png" --points "$work/drawn.pfm" "$work/short.pfm" "${diff[@]}"
expect_refusal "compare a folder" "^vitrum: error: $work: not a regular file$" compare "$work" "$work/a.png" "${diff[@]}"
expect_refusal "compare a device" "^vitrum: error: /dev/zero: not a regular file$" compare "$work/a.png" /dev/zero "${diff[@]}"
mkfifo "$work/fifo"
expect_refusal "compare a FIFO (without waiting for a writer)" "^vitrum: error: $work/fifo: not a regular file$" compare "$work/fifo" "$work/a.png" "${diff[@]}"
"${py[@]}" - "$work" <<'PY'
import struct, sys, zlib
# Two PNG headers that claim many pixels and hold none: refused by size before any decoding.
def claim(name, w, h):
    chunk = lambda kind, data: (struct.pack('>I', len(data)) + kind + data +
                                struct.pack('>I', zlib.crc32(kind + data)))
    open(sys.argv[1] + '/' + name, 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(
        b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 6, 0, 0, 0)) + chunk(b'IEND', b''))
claim('claims-16384.png', 16384, 16384)
claim('claims-16000.png', 16000, 16384)
claim('claims-100000.png', 100000, 100000)
PY
expect_refusal "compare sizes from the headers" "^vitrum: error: $work/claims-16000.png is 16000x16384 but $work/claims-16384.png is 16384x16384: the images must be the same size" compare "$work/claims-16384.png" "$work/claims-16000.png" "${diff[@]}"
expect_refusal "compare an image over the largest side" "^vitrum: error: $work/claims-100000.png: a 100000x100000 image; images may be 1 to 16384 pixels a side" compare "$work/claims-100000.png" "$work/a.png" "${diff[@]}"
expect_refusal "compare search 0" "^vitrum: error: --search 0: must be 1 to 64" compare "$work/a.png" "$work/b.png" --search 0 "${diff[@]}"

expect_output "compare prints the PSNR" "^  whole +768 +34\.15 +0\.9[0-9]+ +308 +5\.000 +5$" compare "$work/a.png" "$work/b.png"
expect_output "compare in a mask ignores the rest" "^  mask +384 +inf +1\.0000 +84 +0\.000 +0$" compare "$work/a.png" "$work/c.png" --mask "$work/mask.png"
expect_output "compare --points prints the geometric error" "^  mean 3\.606 px, p95 3\.606 px, max 3\.606 px" compare "$work/a.png" "$work/b.png" --points "$work/drawn.pfm" "$work/truth.pfm" --search 8
expect_output "compare --diff writes the heat map" "wrote the difference heat map to $work/heat.png" compare "$work/a.png" "$work/b.png" --diff "$work/heat.png"
[[ -s "$work/heat.png" ]] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL no heat.png"; }
if "$vitrum" compare "$work/a.png" "$work/c.png" --mask "$work/mask.png" --json --points "$work/drawn.pfm" "$work/truth.pfm" |
    "${py[@]}" -c 'import json, sys; d = json.load(sys.stdin)
assert abs(d["whole"]["psnr"] - 12.99) < 0.01 and d["masked"]["psnr"] is None and d["masked"]["mse"] == 0, d
assert d["masked"]["pixels"] == 384 and d["points"]["unmatched"] > 0, d'; then
    passed=$((passed + 1))
else
    failed=$((failed + 1)); echo "FAIL compare --json"
fi
expect_refusal "trace --spp 0" "^vitrum: error: --spp 0: must be 1 to 65536" trace --spp 0 --size 8x8 "${out[@]}"
expect_refusal "trace negative depth" "^vitrum: error: --max-depth -1: must be 0 to 64" trace --max-depth -1 --size 8x8 "${out[@]}"
expect_refusal "trace size 0x4" "^vitrum: error: --size '0x4': width and height must be 1 to 16384" trace --size 0x4 "${out[@]}"
expect_refusal "trace unknown camera" "^vitrum: error: <default>: --camera 'nowhere': no such camera" trace --camera nowhere --size 8x8 "${out[@]}"
expect_refusal "trace bad fresnel" "^vitrum: error: --fresnel 'maybe': expected schlick, exact or none" trace --fresnel maybe --size 8x8 "${out[@]}"

expect_output "render the default scene" "rendered <default>, camera 'overview', 64x48 -> $work/out.png" render --size 64x48 --frames 1 "${out[@]}"
[[ -s "$work/out.png" ]] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL no out.png"; }
expect_output "render a file with its camera" "rendered $work/good.gltf, camera 'cam', 32x32" render "$work/good.gltf" --size 32x32 --frames 1 "${out[@]}"
rm -f "$work/out.png" "$work/mask.png"
expect_output "trace the default scene" "traced <default>, camera 'overview', 32x18 -> $work/out.png" trace --size 32x18 --spp 4 --mask-out "$work/mask.png" "${out[@]}"
[[ -s "$work/out.png" && -s "$work/mask.png" ]] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL trace wrote no out.png or mask.png"; }
expect_output "trace a file with its camera" "traced $work/good.gltf, camera 'cam', 16x16" trace "$work/good.gltf" --size 16x16 --threads 1 "${out[@]}"
expect_output "info on the default scene" "7 portals found \(1 mirror, 6 glass\)" info
expect_output "info --views prints the tree" "^  view [0-9]+: reflection of wall_mirror#0 mirrored eye" info --views --camera mirror --max-depth 1
expect_output "render writes the debug views" "wrote [0-9]+ view images to $work/views" render --size 64x48 --frames 1 --max-depth 1 --debug-views "$work/views" "${out[@]}"
expect_output "info --gl" "^renderer: +[^ ]" info --gl
expect_output "export-default" "wrote the default scene to $work/default.glb" export-default "$work/default.glb"
expect_output "info on the exported scene" "7 portals found \(1 mirror, 6 glass\)" info "$work/default.glb"
expect_output "--help lists the commands" "^  export-default +Write" --help
if "$vitrum" bogus >/dev/null 2>&1; then failed=$((failed + 1)); echo "FAIL unknown subcommand exits 0"; else passed=$((passed + 1)); fi

# The portal mask and world points of render, read back by compare.
expect_output "render writes the mask and the points" "world points -> $work/points.pfm" render --camera mirror --size 48x32 --frames 1 --max-depth 1 --mask-out "$work/render-mask.png" --points-out "$work/points.pfm" "${out[@]}"
expect_output "the rendered points compare with themselves" "^  mean 0\.000 px, p95 0\.000 px, max 0\.000 px" compare "$work/out.png" "$work/out.png" --mask "$work/render-mask.png" --points "$work/points.pfm" "$work/points.pfm"
expect_refusal "points with MSAA" "^vitrum: error: --msaa 4: world points and the portal mask are drawn one sample a pixel; use 0" render --msaa 4 --size 8x8 --points-out "$work/p.pfm" "${out[@]}"
expect_output "--eye and --target move the camera" "camera 'eye 0,1.5,3', 16x16" render --eye 0,1.5,3 --target 0,1,0 --fov 70 --size 16x16 --frames 1 "${out[@]}"
expect_refusal "--eye without --target" "^vitrum: error: --eye and --target: give both, or neither" render --eye 0,1,2 "${out[@]}"
expect_refusal "--eye not a point" "^vitrum: error: --eye '1,2': expected X,Y,Z in metres" render --eye 1,2 --target 0,0,0 "${out[@]}"
expect_refusal "--fov 200" "^vitrum: error: --fov 200: must be more than 0 and less than 180 degrees$" render --fov 200 "${out[@]}"
expect_refusal "--fov 0 is refused, not ignored" "^vitrum: error: --fov 0: must be more than 0 and less than 180 degrees$" render --fov 0 "${out[@]}"
expect_refusal "a load limit out of range" "^vitrum: error: --max-image-mib 0: must be 1 to 1048576 \(MiB\)$" --max-image-mib 0 info
expect_refusal "--eye far beyond the scene" "^vitrum: error: --eye '1e30,0,0': each coordinate must be within 1000 km of the origin$" render --eye 1e30,0,0 --target 0,0,0 "${out[@]}"

# Benchmarks, once each at a tiny size: they run and say what they measured.
expect_output "bench table1 prints the table" "^\| 12 \| [0-9.]+ \| " bench table1 --size 64x36 --frames 1 --warmup 0 --json "$work/table1.json"
if "${py[@]}" -c 'import json, sys; d = json.load(open(sys.argv[1]))
assert d["benchmark"] == "table1" and len(d["configurations"]) == 12, d
assert all(c["measured_over_ideal"] > 0 for c in d["configurations"]), d' "$work/table1.json"; then
    passed=$((passed + 1))
else
    failed=$((failed + 1)); echo "FAIL bench table1 --json"
fi
expect_output "bench scene times a file" "measured ÷ ideal" bench scene "$work/good.gltf" --size 32x32 --frames 2 --warmup 0 --trace-json "$work/trace.json"
if "${py[@]}" -c 'import json, sys; d = json.load(open(sys.argv[1]))
names = [e["name"] for e in d["traceEvents"]]
assert "plan" in names and "root geometry" in names and "glFinish" in names, names' "$work/trace.json"; then
    passed=$((passed + 1))
else
    failed=$((failed + 1)); echo "FAIL bench scene --trace-json"
fi
expect_output "bench scaling writes a series" "Cost against recursion depth" bench scaling --axis depth --size 32x18 --frames 1 --warmup 0 --out-dir "$work/scaling"
[[ -s "$work/scaling/depth.dat" ]] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL no depth.dat"; }
expect_refusal "bench --frames 0" "^vitrum: error: --frames 0: must be 1 to 100000" bench table1 --frames 0
expect_refusal "bench scaling --axis bogus" "^vitrum: error: --axis 'bogus': expected all, triangles, portals, depth, resolution or size" bench scaling --axis bogus
expect_refusal "bench a missing scene" "^vitrum: error: $work/nope.gltf: " bench scene "$work/nope.gltf"
# Camera paths: frames along the built-in walk-through, numbered; bad path files refused by line.
expect_output "render along a path" "rendered <default> along <walkthrough> \(10\.00 s at 0\.2 fps, 3 frames\), 32x18 -> $work/walk-0000\.png" render --path walkthrough --fps 0.2 --size 32x18 --max-depth 1 --out "$work/walk.png"
[[ -s "$work/walk-0000.png" && -s "$work/walk-0002.png" && ! -e "$work/walk-0003.png" ]] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL render --path wrote no walk-0000.png to walk-0002.png"; }
expect_output "bench path times every frame" "^\| 3 \| [0-9.]+ \| [0-9.]+ \| " bench path --fps 0.2 --size 32x18 --max-depth 1 --warmup 0 --json "$work/path.json"
"${py[@]}" -c 'import json, sys; d = json.load(open(sys.argv[1])); assert d["benchmark"] == "path" and len(d["frames"]) == 3, d' "$work/path.json" && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL bench path --json"; }
printf '0 0 1 4 0 1 0\n1 0 1 4 oops 1 0\n' >"$work/bad.path"
expect_refusal "a malformed path file" "^vitrum: error: $work/bad.path:2: 'oops' is not a finite number" render --path "$work/bad.path" --out "$work/p.png"
printf 'camera nowhere\n0 0 1 4 0 1 0\n1 0 1 3 0 1 0\n' >"$work/lens.path"
expect_refusal "a path naming an unknown camera" "^vitrum: error: $work/lens.path: camera 'nowhere': no such camera in <default> \(cameras: overview, cube, mirror, corner\)" bench path --path "$work/lens.path"
expect_refusal "a missing path file" "^vitrum: error: $work/none.path: cannot open \(No such file or directory\)" render --path "$work/none.path" --out "$work/p.png"
expect_refusal "--fps 0" "^vitrum: error: --fps 0: must be 0.01 to 1000" render --path walkthrough --fps 0 --out "$work/p.png"
[[ ! -e "$work/p-0000.png" ]] && passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL a refused path wrote frames"; }
if "$vitrum" bench nonsense >/dev/null 2>&1; then failed=$((failed + 1)); echo "FAIL unknown benchmark exits 0"; else passed=$((passed + 1)); fi

echo "cli: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
