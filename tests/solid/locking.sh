#!/usr/bin/env bash
# No-locking evidence (issue 4, test 3): the Lame cylinder at nu = 0.49 on the refinement sequence
# nr = 1, 2, 4, 8 elements through the wall, with the default (locking-free) formulation beside plain
# linear elements (-solid_formulation standard). Prints the table; fails unless, on every mesh, the
# remedy's error is below 1/3 of the plain element's, and its error decreases under refinement down
# to below 0.2 % on the finest mesh.
# Usage: locking.sh SOLID_RUN MESHDIR KIND(hex|tet)
set -u
run=$1; dir=$2; kind=$3
opts="-solid_fixed_x xsym -solid_fixed_y ysym -solid_fixed_z bottom,top -solid_pressure 133.32
      -solid_pressure_group inner -solid_static -solid_verify lame -solid_lame_radii 2e-3,2.5e-3"
status=0; prev=1
printf "%-6s %-22s %-22s\n" mesh "error(default)" "error(standard)"
for nr in 1 2 4 8; do
  good=$($run -solid_mesh $dir/lame-$kind$nr.msh $opts | awk '/^displacement_error_rel =/{print $3}')
  bad=$($run -solid_mesh $dir/lame-$kind$nr.msh $opts -solid_formulation standard | awk '/^displacement_error_rel =/{print $3}')
  printf "%-6s %-22s %-22s\n" $kind$nr "$good" "$bad"
  [ -n "$good" ] && [ -n "$bad" ] || { echo "FAIL: no figure"; exit 1; }
  awk -v g=$good -v b=$bad -v p=$prev 'BEGIN{exit !(g < b/3 && g < p)}' || { echo "FAIL at nr=$nr"; status=1; }
  prev=$good
done
awk -v g=$prev 'BEGIN{exit !(g < 0.002)}' || { echo "FAIL: finest error $prev"; status=1; }
exit $status
