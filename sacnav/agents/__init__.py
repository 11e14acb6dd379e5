"""SAC agent, networks and replay buffer."""
