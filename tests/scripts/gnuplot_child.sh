#!/bin/sh
# SPDX-License-Identifier: MIT
# gnuplot children end with the command: simulate is SIGKILLed while its (fake, slow) gnuplot
# draws; the child must be gone within 3 s instead of writing on into the folder.
# Usage: gnuplot_child.sh VIBROIMPACT_CLI CASE_FILE WORK_DIR
set -u
cli=$1 case_file=$2 work=$3
rm -rf "$work" && mkdir -p "$work/bin" || exit 1
cat >"$work/bin/gnuplot" <<SCRIPT
#!/bin/sh
echo \$\$ >"$work/gnuplot.pid"
exec sleep 60
SCRIPT
chmod +x "$work/bin/gnuplot"
PATH="$work/bin:$PATH" "$cli" simulate "$case_file" --set duration=0.5 --quiet -o "$work/out" >/dev/null 2>&1 &
cli_pid=$!
i=0
while [ ! -s "$work/gnuplot.pid" ] && [ "$i" -lt 200 ]; do sleep 0.1; i=$((i + 1)); done
[ -s "$work/gnuplot.pid" ] || { echo "gnuplot was never started"; kill -9 "$cli_pid"; exit 1; }
child=$(cat "$work/gnuplot.pid")
kill -9 "$cli_pid"
wait "$cli_pid" 2>/dev/null
i=0
while kill -0 "$child" 2>/dev/null && [ "$i" -lt 30 ]; do sleep 0.1; i=$((i + 1)); done
if kill -0 "$child" 2>/dev/null; then
  echo "gnuplot (pid $child) outlived the killed command"; kill -9 "$child"; exit 1
fi
echo "gnuplot child ended with the killed command"
