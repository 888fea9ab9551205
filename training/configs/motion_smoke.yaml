# Smoke test of the whole pipeline at the motion level: a minute or so on 2 cores.
action_level: motion
algo: ppo
team_size: 2
opponent: chase
seed: 0
total_steps: 8192
num_fields: 4                # 8 SB3 slots
env:
  duration: 20.0
learning_rate: 3.0e-4
n_steps: 64                  # x 8 slots = 512 timesteps per rollout
batch_size: 256
n_epochs: 4
net_arch: [64, 64]
eval_every: 4096
eval_matches: 2
eval_duration: 10.0
checkpoint_every: 2048
raw_bench_seconds: 1.0
