#!/usr/bin/env bash
# The viewer as a person meets it, in a virtual X display (Debian's xvfb): its window shows what
# `vitrum render` draws, the panel sits over it, a camera path plays, bad input is refused in one
# line, and with no display at all it says so and points to `vitrum render`.
# Usage: viewer_test.sh VITRUM_BINARY
set -u
vitrum=$1
work=$(mktemp -d)
passed=0
failed=0
# Only vitrum runs with the environment's preload (the sanitizer build's): the X server and
# python are not ours to leak-check.
preload=${LD_PRELOAD:-}
unset LD_PRELOAD
run_vitrum() { env LD_PRELOAD="$preload" "$vitrum" "$@"; }

Xvfb -displayfd 3 -screen 0 1280x720x24 -nolisten tcp 3>"$work/display" 2>"$work/xvfb.log" &
xvfb=$!
trap 'kill $xvfb 2>/dev/null; wait $xvfb 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 100); do [[ -s "$work/display" ]] && break; sleep 0.1; done
[[ -s "$work/display" ]] || { echo "viewer: Xvfb did not start"; cat "$work/xvfb.log"; exit 1; }
export DISPLAY=:$(head -n1 "$work/display")

check() { # check NAME CONDITION-EXIT-STATUS
    if [[ $2 -eq 0 ]]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL $1"; fi
}

# expect_refusal NAME PATTERN ARGS...: non-zero exit, one line on stderr matching PATTERN, and
# no shot.png.
expect_refusal() {
    local name=$1 pattern=$2
    shift 2
    rm -f "$work/shot.png"
    run_vitrum "$@" >"$work/stdout" 2>"$work/stderr"
    local rc=$? lines
    lines=$(wc -l <"$work/stderr")
    [[ $rc -ne 0 && $lines -eq 1 && ! -e "$work/shot.png" ]] && grep -qE -- "$pattern" "$work/stderr"
    local ok=$?
    check "$name (exit $rc, $lines lines: $(head -c 300 "$work/stderr"))" $ok
}

# compare_field A B KEY [MASK]: a number from `vitrum compare --json`.
compare_field() {
    local args=("$1" "$2" --json)
    [[ $# -ge 4 ]] && args+=(--mask "$4")
    run_vitrum compare "${args[@]}" | python3 -c "import json,sys; d=json.load(sys.stdin); k=sys.argv[1].split('.'); print(round(d[k[0]][k[1]]))" "$3"
}

# The window without its panel is the frame `vitrum render` draws, within one 8-bit code (the
# present program encodes sRGB on the GPU, toSrgb8 on the CPU).
run_vitrum view --size 320x180 --frames 3 --no-panel --screenshot "$work/bare.png" >"$work/stdout" 2>"$work/stderr"
check "view --no-panel runs ($(cat "$work/stderr"))" $?
grep -qE "^view: 3 frames at 320x180, median [0-9.]+ ms \([0-9.]+ fps\), panel [0-9.]+ ms median \(hidden\), 129 views" "$work/stdout"
check "view prints its frame statistics: $(cat "$work/stdout")" $?
run_vitrum render --size 320x180 --frames 1 --out "$work/render.png" >/dev/null
largest=$(compare_field "$work/render.png" "$work/bare.png" whole.maxAbsError)
[[ $largest -le 1 ]]
check "the window shows the rendered frame (max difference $largest codes)" $?

# With the panel: it covers the window's left (360 pixels wide from x = 10); right of x = 400
# the window still shows the frame.
run_vitrum view --size 800x450 --frames 3 --screenshot "$work/panel.png" >/dev/null 2>"$work/stderr"
check "view with the panel runs ($(cat "$work/stderr"))" $?
run_vitrum render --size 800x450 --frames 1 --out "$work/render800.png" >/dev/null
python3 - "$work/right.png" <<'PY'
import struct, sys, zlib
w, h = 800, 450
rows = b''.join(b'\0' + b''.join(bytes((255 if x >= 400 else 0, 0, 0, 255)) for x in range(w))
                for y in range(h))
chunk = lambda kind, data: (struct.pack('>I', len(data)) + kind + data +
                            struct.pack('>I', zlib.crc32(kind + data)))
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' +
                              chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 6, 0, 0, 0)) +
                              chunk(b'IDAT', zlib.compress(rows)) + chunk(b'IEND', b''))
PY
whole=$(compare_field "$work/render800.png" "$work/panel.png" whole.maxAbsError)
right=$(compare_field "$work/render800.png" "$work/panel.png" masked.maxAbsError "$work/right.png")
[[ $whole -gt 64 ]]
check "the panel is drawn over the frame (max difference $whole codes)" $?
[[ $right -le 1 ]]
check "right of the panel the window shows the frame (max difference $right codes)" $?

# The view tree and each portal's image (read back every frame and shown as textures).
run_vitrum view --size 800x450 --frames 3 --open tree,images --screenshot "$work/open.png" >/dev/null 2>"$work/stderr"
check "view with the view tree and portal images open runs ($(cat "$work/stderr"))" $?
opened=$(compare_field "$work/panel.png" "$work/open.png" whole.maxAbsError)
[[ $opened -gt 64 ]]
check "the open sections change the panel (max difference $opened codes)" $?

# A camera path flies, then the window closes after the frames asked for.
run_vitrum view --size 160x90 --frames 3 --no-panel --play walkthrough --max-depth 1 >"$work/stdout" 2>"$work/stderr"
check "view --play walkthrough runs ($(cat "$work/stderr"))" $?

# Bad input: one line, nothing written.
expect_refusal "unknown camera" "^vitrum: error: <default>: --camera 'nowhere': no such camera" view --camera nowhere --frames 1 --screenshot "$work/shot.png"
expect_refusal "size 0x0" "^vitrum: error: --size '0x0': width and height must be 1 to 16384" view --size 0x0 --frames 1 --screenshot "$work/shot.png"
expect_refusal "negative frames" "^vitrum: error: .*--frames" view --frames -1 --screenshot "$work/shot.png"
expect_refusal "a missing path file" "^vitrum: error: $work/none.path: cannot open \(No such file or directory\)" view --play "$work/none.path" --frames 1 --screenshot "$work/shot.png"
expect_refusal "an unknown section" "^vitrum: error: --open 'tree,nonsense': 'nonsense' is not a section \(cameras, settings, portals, tree, images\)" view --open tree,nonsense --frames 1 --screenshot "$work/shot.png"
expect_refusal "an unwritable screenshot" "^vitrum: error: /proc/shot.png: " view --size 32x18 --frames 1 --no-panel --screenshot /proc/shot.png
DISPLAY= expect_refusal "no display" "^vitrum: error: no display to open a window on .*vitrum render draws the same scene into a PNG without one" view --frames 1 --screenshot "$work/shot.png"
run_vitrum --help | grep -qE "^  view +Fly through a scene"
check "vitrum --help lists view" $?

echo "viewer: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
