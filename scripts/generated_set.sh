# Sourced by scripts/held_out.sh and scripts/held_out_bdla_describe.sh: generated_set TOOL DIR writes
# the generated creatures set into DIR (labels.csv + meshes/) unless DIR/.done says it is there:
# 6 classes x 10 poses, pose seed 7000 + 100 x class + pose, limb length 0.8 .. 1.2 (by pose),
# 0.1 mean edge lengths of normal noise, 40 grid cells (2k to 14k vertices).
generated_set() {
  local tool=$1 gen=$2 scales=(0.8 0.9 1.0 1.1 1.2) c=0 creature p
  [ -f "$gen/.done" ] && return 0
  echo "generating creatures into $gen" >&2
  rm -rf "$gen"
  mkdir -p "$gen/meshes"
  echo "file,class" > "$gen/labels.csv"
  for creature in biped quadruped hand octopus snake table; do
    for p in 0 1 2 3 4 5 6 7 8 9; do
      "$tool" generate "$creature" -o "$gen/meshes/${creature}_$p.off" --seed $((7000 + 100 * c + p)) \
        --resolution 40 --noise 0.1 --limb-scale "${scales[p % 5]}" >/dev/null
      echo "meshes/${creature}_$p.off,$creature" >> "$gen/labels.csv"
    done
    c=$((c + 1))
  done
  touch "$gen/.done"
}
