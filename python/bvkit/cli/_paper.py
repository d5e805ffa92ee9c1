"""The published figures of Karlsson, Winberg and Larsson, "Parallel Construction of
Bounding Volumes" (SIGRAD 2010), transcribed from its Tables 1 to 5.

The paper's machine: Intel Core 2 Quad Q8200 (2.33 GHz), Windows 7 32-bit,
MSVC 2008 release mode, 4-wide SSE; times are the *average* of 20 repetitions
after one warm-up run, in milliseconds. "Seq" is its sequential code, "SSE" the
vectorised one, S = Seq / SSE. Table 4's radii are in units of each mesh's
AABB longest side (the mesh scaled so that side is 1).

Keys are the lower-case mesh names, as the shared mesh files are named
(frog.ply, ..., hand.ply). Whether a file *is* the paper's mesh is decided by
comparing its vertex and triangle counts with TABLE1 (bvkit bench does that).
"""

from __future__ import annotations

#: Table 1: mesh -> (paper's name, n_v, n_t).
TABLE1 = {
    "frog": ("Frog", 4010, 7964),
    "chair": ("Chair", 7260, 14372),
    "tiger": ("Tiger", 30892, 61766),
    "bunny": ("Bunny", 32875, 65536),
    "horse": ("Horse", 48485, 96966),
    "golfball": ("Golfball", 100722, 201440),
    "hand": ("Hand", 327323, 654666),
}

#: Table 2 (AABB and k-DOP times, ms): mesh -> volume kind -> (Seq, SSE, S).
TABLE2 = {
    "frog": {
        "aabb": (0.028, 0.003, 9.11),
        "kdop14": (0.088, 0.010, 9.23),
        "kdop26": (0.160, 0.018, 8.78),
    },
    "chair": {
        "aabb": (0.048, 0.006, 8.68),
        "kdop14": (0.142, 0.017, 8.25),
        "kdop26": (0.257, 0.032, 7.97),
    },
    "tiger": {
        "aabb": (0.205, 0.024, 8.64),
        "kdop14": (0.595, 0.073, 8.20),
        "kdop26": (1.079, 0.138, 7.84),
    },
    "bunny": {
        "aabb": (0.217, 0.025, 8.62),
        "kdop14": (0.634, 0.077, 8.27),
        "kdop26": (1.152, 0.145, 7.95),
    },
    "horse": {
        "aabb": (0.330, 0.038, 8.72),
        "kdop14": (0.965, 0.114, 8.49),
        "kdop26": (1.755, 0.214, 8.20),
    },
    "golfball": {
        "aabb": (0.670, 0.080, 8.34),
        "kdop14": (1.956, 0.240, 8.17),
        "kdop26": (3.548, 0.448, 7.93),
    },
    "hand": {
        "aabb": (2.260, 0.514, 4.40),
        "kdop14": (6.482, 0.910, 7.12),
        "kdop26": (11.721, 1.588, 7.38),
    },
}

#: Table 3 (sphere times, ms): mesh -> method -> (Seq, SSE, S).
TABLE3 = {
    "frog": {
        "epos6": (0.071, 0.021, 3.32),
        "epos14": (0.132, 0.036, 3.68),
        "epos26": (0.207, 0.056, 3.69),
        "ritter": (0.053, 0.019, 2.78),
    },
    "chair": {
        "epos6": (0.120, 0.033, 3.67),
        "epos14": (0.223, 0.056, 4.00),
        "epos26": (0.338, 0.091, 3.73),
        "ritter": (0.088, 0.029, 3.02),
    },
    "tiger": {
        "epos6": (0.491, 0.114, 4.31),
        "epos14": (0.889, 0.190, 4.67),
        "epos26": (1.384, 0.299, 4.63),
        "ritter": (0.365, 0.111, 3.30),
    },
    "bunny": {
        "epos6": (0.524, 0.123, 4.25),
        "epos14": (0.949, 0.203, 4.67),
        "epos26": (1.474, 0.317, 4.65),
        "ritter": (0.389, 0.119, 3.27),
    },
    "horse": {
        "epos6": (0.786, 0.190, 4.13),
        "epos14": (1.428, 0.324, 4.40),
        "epos26": (2.227, 0.509, 4.37),
        "ritter": (0.595, 0.198, 3.00),
    },
    "golfball": {
        "epos6": (1.607, 0.367, 4.38),
        "epos14": (2.915, 0.616, 4.73),
        "epos26": (4.538, 0.958, 4.74),
        "ritter": (1.208, 0.365, 3.30),
    },
    "hand": {
        "epos6": (5.383, 1.444, 3.73),
        "epos14": (9.668, 2.245, 4.31),
        "epos26": (15.047, 3.339, 4.51),
        "ritter": (4.055, 1.442, 2.81),
    },
}

#: Table 4 (radii, AABB longest side = 1): mesh -> method -> (Seq, SSE); "exact" is
#: the paper's "Optimal" column (one value, given as (r, r)).
TABLE4 = {
    "frog": {
        "exact": (0.59903, 0.59903),
        "epos6": (0.61349, 0.61349),
        "epos14": (0.60019, 0.60019),
        "epos26": (0.59903, 0.59903),
        "ritter": (0.65965, 0.65040),
    },
    "chair": {
        "exact": (0.63776, 0.63776),
        "epos6": (0.69474, 0.68974),
        "epos14": (0.64359, 0.64359),
        "epos26": (0.63792, 0.63793),
        "ritter": (0.73014, 0.72789),
    },
    "tiger": {
        "exact": (0.51397, 0.51397),
        "epos6": (0.52531, 0.52531),
        "epos14": (0.51507, 0.51507),
        "epos26": (0.51507, 0.51507),
        "ritter": (0.53835, 0.53835),
    },
    "bunny": {
        "exact": (0.64321, 0.64321),
        "epos6": (0.65017, 0.65017),
        "epos14": (0.64423, 0.64423),
        "epos26": (0.64415, 0.64415),
        "ritter": (0.67694, 0.67694),
    },
    "horse": {
        "exact": (0.62897, 0.62897),
        "epos6": (0.63023, 0.63023),
        "epos14": (0.62899, 0.62899),
        "epos26": (0.62897, 0.62897),
        "ritter": (0.63476, 0.63476),
    },
    "golfball": {
        "exact": (0.50110, 0.50110),
        "epos6": (0.50155, 0.50154),
        "epos14": (0.50145, 0.50145),
        "epos26": (0.50114, 0.50114),
        "ritter": (0.51531, 0.50350),
    },
    "hand": {
        "exact": (0.52948, 0.52948),
        "epos6": (0.52949, 0.52951),
        "epos14": (0.52949, 0.52951),
        "epos26": (0.52949, 0.52950),
        "ritter": (0.52949, 0.52951),
    },
}

#: Table 5 (26-DOP, SSE + OpenMP threads, ms): mesh -> {cores: ms}.
TABLE5 = {
    "frog": {1: 0.018, 2: 0.079, 4: 0.030},
    "chair": {1: 0.032, 2: 0.086, 4: 0.037},
    "tiger": {1: 0.138, 2: 0.129, 4: 0.060},
    "bunny": {1: 0.145, 2: 0.143, 4: 0.065},
    "horse": {1: 0.214, 2: 0.178, 4: 0.081},
    "golfball": {1: 0.448, 2: 0.297, 4: 0.140},
    "hand": {1: 1.588, 2: 0.897, 4: 0.452},
}


def status(mesh: str, n_v: int, n_t: int) -> str:
    """ "paper" if (n_v, n_t) are the paper's counts for `mesh`, "substitute" if the name is
    one of the paper's meshes with other counts, "" otherwise."""
    row = TABLE1.get(mesh)
    if row is None:
        return ""
    return "paper" if (row[1], row[2]) == (n_v, n_t) else "substitute"
