#!/usr/bin/env python3
"""Independent reimplementation of TrialKey::hash (src/core/rng.cpp) from its documented algorithm.

Rng.KeyHashIsStableAcrossReleases pins the values this prints; rerun it only to check them, never to
update them (a changed hash means old results files no longer pair with new ones).
"""
M = (1 << 64) - 1


def fnv1a64(s):
    h = 0xCBF29CE484222325
    for c in s.encode():
        h = ((h ^ c) * 0x100000001B3) & M
    return h


def splitmix64_finaliser(x):
    x = (x + 0x9E3779B97F4A7C15) & M
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & M
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & M
    return x ^ (x >> 31)


def trial_key_hash(suite_seed, terrain, seed_index, trial_index):
    h = splitmix64_finaliser(suite_seed)
    h = splitmix64_finaliser(h ^ fnv1a64(terrain))
    return splitmix64_finaliser(h ^ ((seed_index << 32) | trial_index))


if __name__ == "__main__":
    for key in [(0, "", 0, 0), (1, "flat", 0, 0), (42, "stairs_up", 2, 499), (7, "gaps", 4294967295, 1)]:
        print(key, hex(trial_key_hash(*key)))
