#!/usr/bin/env bash
# Ends the daemons tests/cluster/start_slurm.sh DIR started, by their PID files, and
# removes the /etc/slurm/slurm.conf it wrote (only that one: it names DIR on line 1).
DIR=$(realpath -m "${1:?usage: stop_slurm.sh DIR}")
for name in slurmd slurmctld munge; do
    f="$DIR/$name.pid"
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
done
CONF_PATH=/etc/slurm/slurm.conf
if [ -f "$CONF_PATH" ] && head -1 "$CONF_PATH" | grep -qx "# written by shearjam tests/cluster/start_slurm.sh $DIR"; then
    rm -f "$CONF_PATH"
fi
