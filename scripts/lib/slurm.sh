# Helpers of the scripts that submit to Slurm (paper_slurm.sh, soak.sh --slurm); sourced, after the
# script has defined die() (its message and exit code 2).

# Job $1's record from scontrol (empty once the controller has forgotten it).
jobInfo() { scontrol show job "$1" 2> /dev/null || true; }

# "1-3,5,7-9" from sorted numbers: an --array list.
ranges() {
  local out="" lo="" hi="" n
  for n in "$@"; do
    if [ -n "$hi" ] && [ "$n" = $((hi + 1)) ]; then hi=$n; continue; fi
    [ -z "$lo" ] || out+="${out:+,}$lo$([ "$hi" = "$lo" ] || echo "-$hi")"
    lo=$n
    hi=$n
  done
  [ -z "$lo" ] || out+="${out:+,}$lo$([ "$hi" = "$lo" ] || echo "-$hi")"
  echo "$out"
}

# An earlier submission to the same folder, recorded in $1 ("ARRAY MERGE", ARRAY "-" when none):
# refuses (die) while any of its jobs is queued or running, which would race this one, and cancels
# its merge when that waits for ever (afterok cannot be met once a task failed). $2 names the
# folder, $3 the script, $4 what the tasks are ("shards", "batches").
settleEarlierSubmission() {
  local jobs_file=$1 folder=$2 who=$3 what=$4 old_array="" old_merge="" j
  [ -f "$jobs_file" ] || return 0
  read -r old_array old_merge < "$jobs_file" || true
  [ "${old_array:-}" != - ] || old_array=""
  for j in $old_array ${old_merge:-}; do
    if grep -Eq 'JobState=(RUNNING|CONFIGURING|COMPLETING)' <<< "$(jobInfo "$j")"; then
      die "job $j of an earlier submission to $folder is still running: wait for it, or scancel $j"
    fi
  done
  for j in $old_array; do
    if grep -q 'JobState=PENDING' <<< "$(jobInfo "$j")"; then
      die "job $j of an earlier submission to $folder is still queued: wait for it, or scancel $j"
    fi
  done
  if [ -n "${old_merge:-}" ] && grep -q 'JobState=PENDING' <<< "$(jobInfo "$old_merge")"; then
    scancel "$old_merge"
    echo "$who: cancelled the earlier merge job $old_merge (its $what did not all finish)"
  fi
}
