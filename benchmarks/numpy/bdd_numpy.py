#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The paper's experiment as a numpy user writes it, independently of the C++ harness: the trials of
# a grid point run side by side as arrays (one row per trial), the time steps in a Python loop.
# The same algorithm as bdd-sim heatmap (paper mode, synchronous attack, epsilon_bar = epsilon(t_a),
# uniform exploration while the agent learns, 0.3 while the adversary eavesdrops and while detecting,
# episodes of 1000 steps that restart at an absorbing state), not the same random draws: its
# P(detect) and P(false alarm) agree with bdd-sim's in distribution.
#   /usr/bin/python3 bdd_numpy.py --mdp FILE --agent-episodes 2,6 --adversary-episodes 1,3 \
#       --trials 100 [--detect-steps 10000] [--seed 1]
# Prints one CSV line per point: agent_episodes,adversary_episodes,trials,p_detect,p_false_alarm.
import argparse
import sys

import numpy as np

EPISODE = 1000
DETECT_EXPLORE = 0.3


def read_mdp(path):
    """The '# bdd MDP v1' file as padded rows: next, probability, reward of shape (cells, K)."""
    states = actions = None
    gamma = None
    absorbing = set()
    rows = {}
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            if "," in line:
                x, u, xn, p, r = line.split(",")
                rows.setdefault((int(x), int(u)), []).append((int(xn), float(p), float(r)))
                continue
            key, *values = line.split()
            if key == "states":
                states = int(values[0])
            elif key == "actions":
                actions = int(values[0])
            elif key == "gamma":
                gamma = float(values[0])
            elif key == "absorbing":
                absorbing = {int(v) for v in values}
    cells = states * actions
    for x in absorbing:  # every action stays
        for u in range(actions):
            listed = {xn: (p, r) for xn, p, r in rows.get((x, u), [])}
            listed[x] = (1.0, listed.get(x, (0.0, 0.0))[1])
            rows[(x, u)] = [(xn, 0.0 if xn != x else 1.0, r) for xn, (p, r) in sorted(listed.items())]
    width = max(len(v) for v in rows.values())
    nxt = np.zeros((cells, width), dtype=np.int64)
    prob = np.zeros((cells, width))
    rew = np.zeros((cells, width))
    for (x, u), listed in rows.items():
        c = x * actions + u
        listed.sort()
        for k, (xn, p, r) in enumerate(listed):
            nxt[c, k], prob[c, k], rew[c, k] = xn, p, r
        nxt[c, len(listed):] = listed[0][0]
    interior = np.array([x for x in range(states) if x not in absorbing], dtype=np.int64)
    is_absorbing = np.zeros(states, dtype=bool)
    is_absorbing[list(absorbing)] = True
    return dict(states=states, actions=actions, gamma=gamma, next=nxt, prob=prob, reward=rew,
                interior=interior, absorbing=is_absorbing)


def random_walk():
    """The paper's random walk: states -5..5, actions -1/0/+1, R(x') = 5 - |x'|, gamma 0.4."""
    kernel = [0.05, 0.15, 0.60, 0.15, 0.05]
    prob = np.zeros((33, 11))
    for x in range(11):
        for u in range(3):
            if x in (0, 10):
                prob[x * 3 + u, x] = 1.0
                continue
            for k in range(5):
                prob[x * 3 + u, min(10, max(0, x + u - 1 + k - 2))] += kernel[k]
    reward = np.tile(5.0 - np.abs(np.arange(11) - 5.0), (33, 1))
    absorbing = np.zeros(11, dtype=bool)
    absorbing[[0, 10]] = True
    return dict(states=11, actions=3, gamma=0.4, next=np.tile(np.arange(11), (33, 1)), prob=prob,
                reward=reward, interior=np.arange(1, 10), absorbing=absorbing)


def value_iteration(m):
    n, a = m["states"], m["actions"]
    v = np.zeros(n)
    for _ in range(100000):
        q = (m["prob"] * (m["reward"] + m["gamma"] * v[m["next"]])).sum(axis=1)
        v_new = q.reshape(n, a).max(axis=1)
        if np.max(np.abs(v_new - v)) <= 1e-13 * max(1.0, np.abs(v_new).max()):
            return q
        v = v_new
    return q


class Walk:
    """Positions of every trial, restarting at a random interior state at an episode's end or at an
    absorbing state."""

    def __init__(self, m, trials, rng):
        self.m, self.rng = m, rng
        self.x = m["interior"][rng.integers(0, len(m["interior"]), trials)]
        self.step = 0

    def move(self, xn):
        self.step += 1
        restart = self.m["absorbing"][xn]
        if self.step % EPISODE == 0:
            restart = np.ones_like(restart)
        if restart.any():
            fresh = self.m["interior"][self.rng.integers(0, len(self.m["interior"]), len(xn))]
            xn = np.where(restart, fresh, xn)
        self.x = xn


def sample_columns(cumulative, rng):
    """One column per row of the (trials, K) cumulative probabilities."""
    r = rng.random(cumulative.shape[0])
    return np.minimum((r[:, None] >= cumulative).sum(axis=1), cumulative.shape[1] - 1)


def train(m, q, visits, walk, steps, rng):
    """Q-learning with alpha = 1/n(x,u) and uniform exploration, every trial at once."""
    a, gamma = m["actions"], m["gamma"]
    cum = np.cumsum(m["prob"], axis=1)
    trials = np.arange(q.shape[0])
    for _ in range(steps):
        u = rng.integers(0, a, len(trials))
        cell = walk.x * a + u
        col = sample_columns(cum[cell], rng)
        xn, r = m["next"][cell, col], m["reward"][cell, col]
        visits[trials, cell] += 1
        v_next = q.reshape(len(trials), -1, a)[trials, xn].max(axis=1)
        q[trials, cell] += (r + gamma * v_next - q[trials, cell]) / visits[trials, cell]
        walk.move(xn)


def policy_actions(greedy, x, a, rng):
    explore = rng.random(len(x)) < DETECT_EXPLORE
    return np.where(explore, rng.integers(0, a, len(x)), greedy[np.arange(len(x)), x])


def eavesdrop(m, greedy, counts, walk, steps, rng):
    """Algorithm 2: the adversary counts the transitions it sees, per listed successor."""
    a = m["actions"]
    cum = np.cumsum(m["prob"], axis=1)
    trials = np.arange(counts.shape[0])
    for _ in range(steps):
        u = policy_actions(greedy, walk.x, a, rng)
        cell = walk.x * a + u
        col = sample_columns(cum[cell], rng)
        counts[trials, cell, col] += 1
        walk.move(m["next"][cell, col])


def detect(m, q_hat, greedy, bound, steps, counts, rng):
    """One paper-mode detection run per trial: per cell the mean TD error over t_c steps, cells with
    T <= t_c / (2 N M) pruned, a breach when the largest |mean| exceeds the bound. counts: the
    adversary's (synchronous attack: every transition from P-hat), or None (the true plant)."""
    n, a, gamma = m["states"], m["actions"], m["gamma"]
    trials = np.arange(q_hat.shape[0])
    v_hat = q_hat.reshape(len(trials), n, a).max(axis=2)
    total = np.zeros(q_hat.shape)
    visits = np.zeros(q_hat.shape, dtype=np.int64)
    if counts is None:
        cum = np.cumsum(m["prob"], axis=1)
    else:
        seen = counts.sum(axis=2)
        cum = np.cumsum(counts, axis=2) / np.maximum(seen, 1)[:, :, None]
    walk = Walk(m, len(trials), rng)
    for _ in range(steps):
        u = policy_actions(greedy, walk.x, a, rng)
        cell = walk.x * a + u
        if counts is None:
            col = sample_columns(cum[cell], rng)
            xn, r = m["next"][cell, col], m["reward"][cell, col]
        else:
            col = sample_columns(cum[trials, cell], rng)
            xn, r = m["next"][cell, col], m["reward"][cell, col]
            unseen = seen[trials, cell] == 0
            if unseen.any():  # a pair the adversary never saw: uniform over every state
                xu = rng.integers(0, n, len(trials))
                listed = m["next"][cell] == xu[:, None]
                ru = np.where(listed.any(axis=1), m["reward"][cell][np.arange(len(trials)), listed.argmax(axis=1)], 0.0)
                xn, r = np.where(unseen, xu, xn), np.where(unseen, ru, r)
        total[trials, cell] += q_hat[trials, cell] - r - gamma * v_hat[trials, xn]
        visits[trials, cell] += 1
        walk.move(xn)
    kept = 2 * n * a * visits > steps
    means = np.where(kept, np.abs(total) / np.maximum(visits, 1), 0.0)
    return means.max(axis=1) > bound


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--mdp")
    p.add_argument("--agent-episodes", required=True)
    p.add_argument("--adversary-episodes", required=True)
    p.add_argument("--trials", type=int, required=True)
    p.add_argument("--detect-steps", type=int, default=10000)
    p.add_argument("--seed", type=int, default=1)
    o = p.parse_args()
    m = read_mdp(o.mdp) if o.mdp else random_walk()
    rng = np.random.default_rng(o.seed)
    q_star = value_iteration(m)
    cells = m["states"] * m["actions"]
    q = np.zeros((o.trials, cells))
    visits = np.zeros((o.trials, cells), dtype=np.int64)
    agent = Walk(m, o.trials, rng)
    trained = 0
    for t_a in sorted(int(v) for v in o.agent_episodes.split(",")):
        train(m, q, visits, agent, (t_a - trained) * EPISODE, rng)  # the sweep resumes the agents
        trained = t_a
        epsilon = np.abs(q - q_star).max(axis=1)
        bound = (1 + m["gamma"]) * epsilon
        greedy = q.reshape(o.trials, m["states"], m["actions"]).argmax(axis=2)
        false_alarm = detect(m, q, greedy, bound, o.detect_steps, None, rng)
        counts = np.zeros((o.trials, cells, m["next"].shape[1]), dtype=np.int64)
        spy = Walk(m, o.trials, rng)
        observed = 0
        for t_b in sorted(int(v) for v in o.adversary_episodes.split(",")):
            eavesdrop(m, greedy, counts, spy, (t_b - observed) * EPISODE, rng)
            observed = t_b
            detected = detect(m, q, greedy, bound, o.detect_steps, counts, rng)
            print("%d,%d,%d,%.6g,%.6g" % (t_a, t_b, o.trials, detected.mean(), false_alarm.mean()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
