# Try: raydar world scenarios/examples/world_mine_short.yaml -o /tmp/mine_short
name: world_mine_short
seed: 1
world: { kind: mine, variant: short }
