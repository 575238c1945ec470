#!/usr/bin/env bash
# Bad data through the CLI: never a crash, never a silent exit 0. A corrupt point is treated as no
# measurement; implausible poses, cameras, depth images and gravity are refused naming the file;
# a run that could not compute some instances exits 3 naming the mesh; a report is not replaced
# without --force.
source "$(dirname "$0")/lib.sh"
D="$WORK/small"
expect_exit 0 "$CLI" synth --preset small --out "$D" --quiet

# An ASCII cloud of a plane 1 m away seen by a Kinect (fx = fy = 525), written by awk; argument:
# what to put as the first point ("" for a plain plane).
plane_cloud() {
  printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\n'
  printf 'COUNT 1 1 1 1\nWIDTH 640\nHEIGHT 480\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 307200\n'
  printf 'DATA ascii\n'
  awk -v first="$1" 'BEGIN { for (v = 0; v < 480; v++) for (u = 0; u < 640; u++) {
      if (u == 0 && v == 0 && first != "") { print first; continue }
      printf "%.6f %.6f 1 4286611584\n", (u - 319.5) / 525, (v - 239.5) / 525 } }'
}
cloud="$D/test_set/T_01_synth/cloud_0000000001.pcd"

# x = 3e38 in one point used to abort visibility and export in Embree (SIGABRT).
plane_cloud "3e38 0 1 4286611584" > "$cloud"
expect_exit 0 "$CLI" visibility "$D" --quiet
expect_exit 0 "$CLI" export "$D" --out "$WORK/exported" --format willow --quiet

# A text token in an ASCII cloud used to read as 0.
plane_cloud "0.1 abc 1 4286611584" > "$cloud"
expect_exit 1 "$CLI" visibility "$D" --quiet
expect_in "$WORK/err" "cloud_0000000001.pcd: line 12: 'abc' is not a value of field 'y'"
plane_cloud "" > "$cloud"

# An existing report is not replaced without --force.
echo "keep" > "$WORK/report.csv"
expect_exit 1 "$CLI" visibility "$D" --report "$WORK/report.csv" --quiet
expect_in "$WORK/err" "use --force"
expect_in "$WORK/report.csv" "keep"
expect_exit 0 "$CLI" visibility "$D" --report "$WORK/report.csv" --force --quiet
expect_in "$WORK/report.csv" "scene,scene_name,view"

# A NaN vertex: visibility computes the rest and exits 3 naming the mesh; convert refuses.
mesh="$D/models/object_01/mesh.ply"
cp "$mesh" "$WORK/mesh.ply.good"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n' > "$mesh"
printf 'property float z\nelement face 1\nproperty list uchar int vertex_indices\n' >> "$mesh"
printf 'end_header\n0 0 0\n0.1 0 0\nnan 0.1 0\n3 0 1 2\n' >> "$mesh"
expect_exit 3 "$CLI" visibility "$D" --quiet
expect_in "$WORK/err" "object_01/mesh.ply: vertex 2 is not finite"
expect_in "$WORK/err" "instance(s) were not computed (exit code 3)"
expect_exit 1 "$CLI" convert "$D" --to bop --out "$WORK/converted" --quiet
expect_in "$WORK/err" "object_01/mesh.ply"
[ ! -e "$WORK/converted" ] || fail "a failed convert left $WORK/converted"
cp "$WORK/mesh.ply.good" "$mesh"

# A 14-digit instance number in a TUW annotation name.
ann="$D/annotations/T_01_synth/cloud_0000000000_object_01_12345678901234.txt"
echo "1 0 0 0 0 1 0 0 0 0 1 1 0 0 0 1" > "$ann"
expect_exit 1 "$CLI" info "$D"
expect_in "$WORK/err" "cloud_0000000000_object_01_12345678901234.txt"
rm "$ann"

# BOP: a translation of 1e308 mm, a colour image as depth, zero gravity.
B="$WORK/bop"
expect_exit 0 "$CLI" synth --preset small --format bop --out "$B" --quiet
gt="$B/test/000001/scene_gt.json"
cp "$gt" "$WORK/scene_gt.good"
sed -E -i '0,/"cam_t_m2c":\[[^],]*/s//"cam_t_m2c":[1e308/' "$gt"
expect_exit 1 "$CLI" info "$B"
expect_in "$WORK/err" "scene_gt.json: im_id 0, instance 0"
expect_in "$WORK/err" "the translation of the pose is"
cp "$WORK/scene_gt.good" "$gt"

cp "$B/test/000001/rgb/000000.png" "$B/test/000001/depth/000000.png"
expect_exit 1 "$CLI" visibility "$B" --quiet
expect_in "$WORK/err" "depth/000000.png: depth must be a 16-bit single-channel PNG (BOP), found 8-bit 3-channel"

sed -i 's/-1\.0/0.0/' "$B/gtstudio_dataset.json"
expect_exit 1 "$CLI" info "$B"
expect_in "$WORK/err" "gtstudio_dataset.json: \"gravity\": the direction is zero"
echo "e2e bad data: ok"
