# Self-play at the role level: the opponent is drawn from the policy's last 8 checkpoints
# each rollout; evaluation against chase keeps a fixed yardstick.
action_level: role
algo: maskable_ppo
team_size: 3
opponent: self
eval_opponent: chase
seed: 0
total_steps: 2_000_000
num_fields: 32
role_period: 5
env:
  duration: 120.0
  reward:
    goal: 1.0
    ball_progress: 0.05
n_steps: 128
batch_size: 1024
net_arch: [128, 128]
checkpoint_every: 100_000
pool_size: 8
eval_every: 250_000
