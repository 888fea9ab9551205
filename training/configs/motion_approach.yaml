# Motion-level learning check (a few minutes on 2 cores): one robot against a static
# opponent learns to run to the ball; the figure is the episode return of the approach
# shaping (metres of distance to the ball closed per episode) at the start vs the end.
action_level: motion
algo: ppo
team_size: 1
opponent: static
seed: 0
total_steps: 400_000
num_fields: 16               # 16 SB3 slots
env:
  duration: 20.0             # s per episode = 500 steps
  reward:
    goal: 1.0
    approach: 1.0            # per m the robot gets closer to the ball
learning_rate: 3.0e-4
n_steps: 256                 # x 16 slots = 4,096 timesteps per rollout
batch_size: 1024
n_epochs: 5
net_arch: [64, 64]
eval_every: 100_000
eval_matches: 4
eval_duration: 20.0
checkpoint_every: 100_000
raw_bench_seconds: 2.0
