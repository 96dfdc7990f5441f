# The LAMMPS side of the peers' scripts, sourced by run.sh and paired.sh so
# that both set LAMMPS up the same way. Needs `lmp` (or $LMP) and mpirun.
peers_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
lmp=${LMP:-lmp}

# lammps_prepare PACKING DT_S STEPS WORK: write WORK/packing.data (bonds by
# frostrock's 1.01·(R1+R2) rule) and set LAMMPS_VARS: the contact stiffness
# k_n = E·π·r²/(2r) at the mean radius (E = 9 GPa), bond k = k_n/2, skin
# 0.15 of half the shortest bond rest length, frostrock's time step DT_S.
lammps_prepare() {
  local packing=$1 dt=$2 steps=$3 work=$4 n nb d0 d1 kn kb skin
  read -r n nb d0 d1 < <(python3 "$peers_dir/make_lammps_data.py" "$packing" "$work/packing.data")
  kn=$(python3 -c "
rs=[float(l.split()[3]) for l in open('$packing') if l.split('#')[0].strip()]
import math; r=sum(rs)/len(rs); print(9e9*math.pi*r/2)")
  kb=$(python3 -c "print($kn/2)")
  skin=$(python3 -c "print(0.15*$d0/2)")
  LAMMPS_VARS="-var data $work/packing.data -var steps $steps -var dt $dt -var kn $kn -var kb $kb -var skin $skin"
}

# lammps_run RANKS LOG: one timed run (one rank without MPI), its log in LOG.
lammps_run() {
  local ranks=$1 log=$2
  # shellcheck disable=SC2086 # LAMMPS_VARS is a list of arguments
  if [ "$ranks" -eq 1 ]; then
    (cd "$(dirname "$log")" && "$lmp" -in "$peers_dir/lammps_bench.in" $LAMMPS_VARS -log "$log" > /dev/null)
  else
    (cd "$(dirname "$log")" && mpirun --allow-run-as-root --oversubscribe -np "$ranks" "$lmp" \
      -in "$peers_dir/lammps_bench.in" $LAMMPS_VARS -log "$log" > /dev/null)
  fi
}
