#!/usr/bin/env bash
# plot_task.sh LAYOUT RUN_DIR OUT.png TITLE
# Renders one figure of a gcmsc-sim run (RUN_DIR/log.csv) in the layout of the paper's figures:
#   fz   force (solid) and translation (dashed) along FORCE Z against time (figs 2, 3, 6, 7, 8)
#   rot  motion of the FORCE frame (solid) and rotation of NOM (dashed) against time, deg
#        (figs 11, 13, 14); the FORCE frame's motion is its rotation about NOM z (the hinge)
#   xyz  forces along FORCE X (square), Y (circle), Z (triangle) against time (figs 12, 15)
#   tz   torque (solid) and rotation (dashed) about FORCE Z against time (the bolt tasks; the
#        paper has no figure): FORCE's rotation about NOM z, which is FORCE z where trNom and
#        trForce do not turn (the bolt files)
#   field the tool's distance to the nearest obstacle (solid), its safety distance (dotted, from
#        FIELD_SAFETY_MM when set), the speed of the virtual force field's push (dashed) and,
#        when RUN_DIR/nofield/log.csv exists, the distance with the field off (grey) against
#        time (tasks/field/)
#   env  force along FORCE Z (solid) and the environment coordinate `env` (dashed) against time
#        (dome_cleaning: the normal force and the pad's angle from the surface normal, fig 9 has
#        no plot in the paper)
set -euo pipefail
layout=$1 dir=$2 out=$3 title=$4
csv=$dir/log.csv
[ -s "$csv" ] || { echo "plot_task: no $csv" >&2; exit 1; }
# Column numbers from the header, so the plot follows the log's layout.
col() { head -1 "$csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
t=$(col t); fz=$(col fz); fx=$(col fx); fy=$(col fy); dz=$(col force_dz); mz=$(col mz)
nom=$(col nom_rot); frot=$(col force_rot)
n=$(($(wc -l <"$csv") - 1)); every=$(( n > 600 ? n / 300 : 1 ))
common="set terminal pngcairo noenhanced size 900,560 font 'DejaVu Sans,11'; set output '$out';
set datafile separator ','; set key top left box opaque; set grid; set title '$title';
set xlabel 'time (s)'"
case "$layout" in
  fz)
    gnuplot -e "$common; set ylabel 'force along FORCE Z (N)'; set y2label 'translation along FORCE Z (mm)';
      set ytics nomirror; set y2tics;
      plot '$csv' every ::1 using $t:$fz with lines lw 2 lc rgb 'black' title 'force (N)',
           '' every ::1 using $t:$dz axes x1y2 with lines lw 2 dt 2 lc rgb 'blue' title 'translation (mm)'" ;;
  rot)
    gnuplot -e "$common; set ylabel 'rotation (deg)';
      plot '$csv' every ::1 using $t:$frot with lines lw 2 lc rgb 'black' title 'motion of FORCE frame',
           '' every ::1 using $t:$nom with lines lw 2 dt 2 lc rgb 'blue' title 'rotation of NOM frame (hinge axis)'" ;;
  tz)
    gnuplot -e "$common; set ylabel 'torque about FORCE Z (N-mm)'; set y2label 'rotation about FORCE Z (deg)';
      set ytics nomirror; set y2tics;
      plot '$csv' every ::1 using $t:$mz with lines lw 2 lc rgb 'black' title 'torque (N-mm)',
           '' every ::1 using $t:$frot axes x1y2 with lines lw 2 dt 2 lc rgb 'blue' title 'rotation (deg)'" ;;
  env)
    envc=$(col env)
    gnuplot -e "$common; set ylabel 'force along FORCE Z (N)'; set y2label 'pad angle from the surface normal (deg)';
      set ytics nomirror; set y2tics;
      plot '$csv' every ::1 using $t:$fz with lines lw 2 lc rgb 'black' title 'normal force (N)',
           '' every ::1 using $t:$envc axes x1y2 with lines lw 2 dt 2 lc rgb 'blue' title 'pad angle from normal (deg)'" ;;
  field)
    dist=$(col obstacle_mm); fs=$(col field_speed)
    [ -n "$dist" ] || { echo "plot_task: $csv has no field columns" >&2; exit 1; }
    safety=""
    [ -n "${FIELD_SAFETY_MM:-}" ] && safety=", $FIELD_SAFETY_MM with lines lw 1 dt 3 lc rgb 'red' title 'safety distance (mm)'"
    # The same task run with the field off (make_sim.sh), if there is one.
    [ -s "$dir/nofield/log.csv" ] && safety="$safety, '$dir/nofield/log.csv' every ::1 using $t:$dist with lines lw 2 lc rgb 'gray60' title 'tool distance, field off (mm)'"
    gnuplot -e "$common; set ylabel 'distance to the nearest obstacle (mm)'; set y2label 'field push (mm/s)';
      set ytics nomirror; set y2tics;
      plot '$csv' every ::1 using $t:$dist with lines lw 2 lc rgb 'black' title 'tool distance (mm)',
           '' every ::1 using $t:$fs axes x1y2 with lines lw 2 dt 2 lc rgb 'blue' title 'field push (mm/s)'$safety" ;;
  xyz)
    gnuplot -e "$common; set ylabel 'force (N)';
      plot '$csv' every $every::1 using $t:$fx with linespoints pt 4 ps 0.6 lc rgb 'black' title 'X',
           '' every $every::1 using $t:$fy with linespoints pt 6 ps 0.6 lc rgb 'red' title 'Y',
           '' every $every::1 using $t:$fz with linespoints pt 8 ps 0.6 lc rgb 'blue' title 'Z'" ;;
  *) echo "plot_task: unknown layout $layout" >&2; exit 2 ;;
esac
