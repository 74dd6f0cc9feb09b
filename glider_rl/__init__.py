"""glider-rl: a JSBSim testbed for learned and classical control of an inverted-V-tail glide UAV."""
