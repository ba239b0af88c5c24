#!/usr/bin/env bash
# How a frame's cost grows: README.md's scaling table, from `umbra bench`.
#
#   bash benches/scaling.sh [UMBRA]     (default target/release/umbra)
#
# Prints one markdown row per case: resolution (the showcase, hard
# shadows and none), triangles (a 4 × 4 grid of Phong spheres under a
# sun, 2 thousand to 10 million triangles) and threads. Each figure is the
# median of `umbra bench` frames (maps cached, camera still), with the
# nanoseconds of raster+shade per shaded fragment. The generated scenes go
# to a temporary folder that is removed at the end.
set -euo pipefail
umbra=${1:-target/release/umbra}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One row: label, then the bench arguments.
row() {
    local label=$1
    shift
    "$umbra" bench "$@" --json > "$work/out.json"
    python3 - "$label" "$work/out.json" <<'EOF'
import json, sys
label, path = sys.argv[1], sys.argv[2]
d = json.load(open(path))
stages = {name: spread["median"] for name, spread in d["stages_ms"].items()}
print(f"| {label} | {d['frame_ms']['median']:.1f} ms | {stages['vertex']:.1f} ms | "
      f"{stages['raster+shade']:.1f} ms | {int(d['fragments_shaded_median']):,} | "
      f"{d['ns_per_fragment_median']:.1f} |")
EOF
}

# The sphere grid with spheres of `segments` segments.
spheres() {
    local segments=$1 path="$work/spheres-$1.toml"
    {
        cat <<EOF
[render]
width = 1280
height = 720
background = [0.02, 0.02, 0.03]

[camera]
eye = [0.0, 6.0, 9.0]
target = [0.0, 0.0, 0.0]
fov_y_deg = 45

[ambient]
intensity = [0.1, 0.1, 0.1]

[[light]]
kind = "directional"
direction = [0.5, -1.0, -0.4]
intensity = [0.9, 0.9, 0.85]
EOF
        for i in 0 1 2 3; do
            for j in 0 1 2 3; do
                cat <<EOF

[[object]]
mesh = { shape = "sphere", radius = 0.9, segments = $segments }
translation = [$((2 * i - 3)).0, 0.0, $((2 * j - 3)).0]
shading = "phong"
EOF
            done
        done
    } > "$path"
    echo "$path"
}

echo "| case | frame | vertex | raster+shade | fragments shaded | ns per fragment |"
echo "|---|---|---|---|---|---|"
for size in 640x360 1280x720 1920x1080 3840x2160; do
    for shadows in hard off; do
        row "showcase $size, shadows $shadows" --size "$size" --shadows "$shadows" --frames 10
    done
done
for segments in 12 36 112 354 792; do
    scene=$(spheres "$segments")
    triangles=$((16 * (segments * (segments / 2) * 2 - 2 * segments)))
    row "16 spheres, $triangles triangles" "$scene" --frames 5
done
for threads in 1 2; do
    row "showcase 1280x720, shadows hard, $threads thread(s)" --shadows hard --threads "$threads" --frames 10
done
