# Sourced by the bench scripts: scaling_sweep_config NAME EPISODES prints the 10-run sweep they
# time (obstacle2d BT-SAC, n in {1, 5, 10, 20, 30} x 2 seeds, EPISODES each).
scaling_sweep_config() {
  cat <<CFG
name: "$1"
task: "obstacle2d"
methods: ["bt-sac"]
num_contexts: [1, 5, 10, 20, 30]
num_seeds: 2
episodes: $2
CFG
}
