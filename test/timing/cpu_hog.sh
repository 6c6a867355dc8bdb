# cpu_hog.sh: sourced by the timing tests. hog_start SECONDS loads both
# cores (stress-ng from Debian, or two spinning processes where it is
# missing) until hog_stop or the time is up; hog_pids holds the processes.
hog_pids=""
hog_start() {
  if command -v stress-ng >/dev/null 2>&1; then
    stress-ng --cpu 2 --timeout "$1" --quiet &
    hog_pids=$!
    echo "CPU hog: stress-ng --cpu 2"
  else
    for _ in 1 2; do
      timeout "$1" sh -c 'while :; do :; done' &
      hog_pids="$hog_pids $!"
    done
    echo "CPU hog: two spinning processes (stress-ng not installed)"
  fi
}
hog_stop() {
  for p in $hog_pids; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  hog_pids=""
}
