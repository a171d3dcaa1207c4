# Workers: what executes episodes. rollout/ (tick a tree against a world, form upper-level
# transitions) comes first; sim/ (Bullet worlds and their BT nodes) implements its interfaces.
add_subdirectory(rollout)
add_subdirectory(sim)
