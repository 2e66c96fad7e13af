#!/usr/bin/env python3
"""Tests of the Python module xsr (python/module.cpp and the files beside it); the ctest `python`.

    PYTHONPATH=build/python XSR_SOURCE_DIR=. /usr/bin/python3 tests/python/test_xsr.py

Plain unittest: exits non-zero when a test fails and prints a closing line either way.
"""
import math
import os
import sys
import tempfile
import threading
import time
import unittest
import warnings

import numpy as np

import xsr

SOURCE_DIR = os.environ.get("XSR_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

# A unit sphere cut by three planes z = -0.5, 0, 0.5 and the planes x = 0, y = 0. The circles
# have 48 points placed so that circles of crossing planes share their crossing points.
CIRCLE_POINTS = 48


def circle(n, d, u, v, points=CIRCLE_POINTS):
    """The sphere's circle on the plane n.x = d, as a (points, 3) array; u, v span the plane."""
    n, u, v = (np.asarray(a, dtype=float) for a in (n, u, v))
    r = math.sqrt(1.0 - d * d)
    t = 2.0 * np.pi * np.arange(points) / points
    return d * n + r * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)


def sphere_sections(domain=None):
    sections = []
    for d in (-0.5, 0.0, 0.5):
        sections.append(xsr.Section3((0, 0, d), (0, 0, 1), [circle((0, 0, 1), d, (1, 0, 0), (0, 1, 0))]))
    sections.append(xsr.Section3((0, 0, 0), (1, 0, 0), [circle((1, 0, 0), 0.0, (0, 1, 0), (0, 0, 1))]))
    sections.append(xsr.Section3((0, 0, 0), (0, 1, 0), [circle((0, 1, 0), 0.0, (1, 0, 0), (0, 0, 1))]))
    return xsr.Sections3(sections, domain=domain)


def disc_sections(lines=8):
    """The unit disc cut by `lines` lines through its centre (examples2d/reconstruct_lines.cpp)."""
    origins, normals, contours = [], [], []
    for k in range(lines):
        a = math.pi * k / lines
        origins.append((0.0, 0.0))
        normals.append((-math.sin(a), math.cos(a)))   # the line runs along (cos a, sin a)
        contours.append([np.array([[-math.cos(a), -math.sin(a)], [math.cos(a), math.sin(a)]])])
    return xsr.Sections2.from_arrays(origins, normals, contours)


def mesh_volume(V, F):
    """Divergence theorem: the sum of the signed tetrahedra (origin, a, b, c)."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0


def curve_area(V, E):
    """Shoelace sum over the edges (the interior on their left)."""
    p, q = V[E[:, 0]], V[E[:, 1]]
    return 0.5 * (p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]).sum()


TIMING_KEYS = {"partition", "face_meshes", "field", "interpolation", "extraction", "total", "cells",
               "boundary_vertices", "boundary_simplices", "grid_points", "pairs", "pairs_per_second", "threads",
               "device"}


class Sphere(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # The domain is longer along x than along y and z, so that the field's axes are told apart.
        cls.domain = ((-1.2, -1.15, -1.1), (2.4, 1.15, 1.1))
        cls.sections = sphere_sections(domain=cls.domain)
        cls.r = xsr.reconstruct(cls.sections, resolution=32, threads=2)

    def test_shapes(self):
        r = self.r
        self.assertIsInstance(r, xsr.Result3)
        self.assertEqual(r.V.ndim, 2)
        self.assertEqual(r.V.shape[1], 3)
        self.assertEqual(r.F.shape[1], 3)
        self.assertEqual(r.N.shape, r.V.shape)
        self.assertGreater(len(r.F), 100)
        self.assertEqual(r.V.dtype, np.float64)
        self.assertTrue(np.issubdtype(r.F.dtype, np.integer))
        self.assertGreaterEqual(r.F.min(), 0)
        self.assertLess(r.F.max(), len(r.V))
        self.assertTrue(np.all(np.isfinite(r.V)))
        # on or near the unit sphere
        radius = np.linalg.norm(r.V, axis=1)
        self.assertLess(np.abs(radius - 1.0).max(), 0.15)

    def test_closed_and_oriented(self):
        F = self.r.F
        directed = {}
        for a, b, c in F.tolist():
            for e in ((a, b), (b, c), (c, a)):
                directed[e] = directed.get(e, 0) + 1
        self.assertTrue(all(n == 1 for n in directed.values()), "a directed edge is in two triangles")
        for (a, b) in directed:
            self.assertIn((b, a), directed, "edge %d-%d is on one triangle only" % (a, b))
        # Euler characteristic of a sphere
        self.assertEqual(len(self.r.V) - len(directed) // 2 + len(F), 2)

    def test_volume(self):
        volume = mesh_volume(self.r.V, self.r.F)
        self.assertGreater(volume, 0, "triangles must be counter-clockwise seen from outside")
        self.assertAlmostEqual(volume / (4.0 / 3.0 * math.pi), 1.0, delta=0.05)

    def test_field_order(self):
        r = self.r
        lo, hi = map(np.asarray, self.domain)
        nz, ny, nx = r.field.shape
        self.assertGreater(nx, ny)
        self.assertGreaterEqual(ny, nz)
        # the samples span the domain on every axis
        np.testing.assert_allclose(r.origin + r.spacing * (np.array([nx, ny, nz]) - 1), 2 * (lo + hi) / 2 - r.origin,
                                   atol=1e-9)
        self.assertLessEqual(abs(r.spacing * (nx - 1) - (hi[0] - lo[0])), 1e-9)

        def index(p):
            i, j, k = np.rint((np.asarray(p) - r.origin) / r.spacing).astype(int)
            return k, j, i

        self.assertGreaterEqual(r.field[index((0.0, 0.0, 0.0))], 0.0)
        self.assertGreaterEqual(r.field[index((0.6, 0.0, 0.0))], 0.0)
        self.assertLess(r.field[index((1.8, 0.0, 0.0))], 0.0)     # outside, beyond x = 1
        self.assertLess(r.field[index((0.0, 1.1, 0.0))], 0.0)
        self.assertLess(r.field[0, 0, 0], 0.0)                     # a corner of the domain
        # the sample (i, j, k) at (1.8, 0, 0) would be inside if the axes were swapped
        self.assertGreaterEqual(r.field[index((0.0, 0.0, 0.6))], 0.0)
        # the field is the one the mesh is the zero level set of: inside where the mesh is
        xs = r.origin[0] + r.spacing * np.arange(nx)
        row = r.field[index((0, 0, 0))[0], index((0, 0, 0))[1], :]
        inside = xs[row >= 0]
        self.assertAlmostEqual(inside.min(), -1.0, delta=2 * r.spacing)
        self.assertAlmostEqual(inside.max(), 1.0, delta=2 * r.spacing)

    def test_result_attributes(self):
        r = self.r
        np.testing.assert_array_equal(r.domain[0], self.domain[0])
        np.testing.assert_array_equal(r.domain[1], self.domain[1])
        self.assertEqual(set(r.timings), TIMING_KEYS)
        self.assertEqual(r.timings["threads"], 2)
        # sparse by default: the samples summed are some of the field's, the others are +-inf
        self.assertGreaterEqual(r.timings["grid_points"], np.isfinite(r.field).sum())
        self.assertLess(r.timings["grid_points"], r.field.size)
        self.assertGreater(r.timings["cells"], 1)
        self.assertGreaterEqual(r.timings["total"], r.timings["interpolation"])
        self.assertIsInstance(r.timings["device"], str)
        self.assertIsInstance(r.warnings, list)
        self.assertTrue(all(isinstance(w, str) for w in r.warnings))
        self.assertIn("Result3", repr(r))

    def test_default_domain(self):
        r = xsr.reconstruct(sphere_sections(), resolution=24)
        nz, ny, nx = r.field.shape
        self.assertEqual(nx, 24)
        np.testing.assert_allclose(r.domain[0], [-1.1] * 3, atol=1e-9)
        np.testing.assert_allclose(r.domain[1], [1.1] * 3, atol=1e-9)
        self.assertAlmostEqual(mesh_volume(r.V, r.F) / (4.0 / 3.0 * math.pi), 1.0, delta=0.06)

    def test_interpolation_across(self):
        # a stack of parallel planes goes across their normal, oblique planes along each cell's
        # own direction
        stack = xsr.Sections3([xsr.Section3((0, 0, d), (0, 0, 1), [circle((0, 0, 1), d, (1, 0, 0), (0, 1, 0))])
                               for d in (-0.6, -0.2, 0.2, 0.6)])
        r = xsr.reconstruct(stack, resolution=24, interpolation="across", gradient="surface")
        self.assertEqual(r.warnings, [])
        self.assertGreater(len(r.F), 0)
        oblique = xsr.reconstruct(sphere_sections(), resolution=24, interpolation="across", gradient="surface")
        self.assertFalse(any("across" in w for w in oblique.warnings))
        self.assertAlmostEqual(mesh_volume(oblique.V, oblique.F) / (4.0 / 3.0 * math.pi), 1.0, delta=0.06)


class Disc(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sections = disc_sections()
        cls.r = xsr.reconstruct(cls.sections, resolution=64)

    def test_curve(self):
        r = self.r
        self.assertIsInstance(r, xsr.Result2)
        self.assertEqual(r.V.shape[1], 2)
        self.assertEqual(r.E.shape[1], 2)
        self.assertGreater(len(r.E), 20)
        self.assertGreaterEqual(r.E.min(), 0)
        self.assertLess(r.E.max(), len(r.V))
        # closed: every vertex starts one edge and ends one
        self.assertEqual(sorted(r.E[:, 0].tolist()), sorted(r.E[:, 1].tolist()))
        self.assertAlmostEqual(curve_area(r.V, r.E), math.pi, delta=0.03 * math.pi)

    def test_field_order(self):
        # a domain wider than high: field is (ny, nx)
        s = disc_sections()
        s.domain = ((-1.2, -1.1), (3.0, 1.1))
        r = xsr.reconstruct(s, resolution=48)
        ny, nx = r.field.shape
        self.assertGreater(nx, ny)

        def index(p):
            i, j = np.rint((np.asarray(p) - r.origin) / r.spacing).astype(int)
            return j, i

        self.assertGreaterEqual(r.field[index((0.0, 0.0))], 0.0)
        self.assertGreaterEqual(r.field[index((0.0, 0.6))], 0.0)
        self.assertLess(r.field[index((2.0, 0.0))], 0.0)
        self.assertLess(r.field[index((0.0, 1.05))], 0.0)

    def test_attributes(self):
        r = self.r
        self.assertEqual(set(r.timings), TIMING_KEYS)
        self.assertIsInstance(r.warnings, list)
        self.assertEqual(r.field.shape, (64, 64))
        self.assertEqual(r.origin.shape, (2,))


class OpenCL(unittest.TestCase):
    def test_same_field_as_cpu(self):
        s = sphere_sections()
        cpu = xsr.reconstruct(s, resolution=20, backend="cpu")
        try:
            gpu = xsr.reconstruct(s, resolution=20, backend="opencl")
        except xsr.InputError as e:
            # only a build without the backend skips; a build with it needs a device (PoCL)
            if "has no OpenCL" in str(e):
                self.skipTest(str(e))
            raise
        self.assertIn("opencl", gpu.timings["device"])
        self.assertEqual(gpu.field.shape, cpu.field.shape)
        # the same samples evaluated, their values within the C++ suite's 1e-9 (1 + max |F|)
        np.testing.assert_array_equal(np.isfinite(gpu.field), np.isfinite(cpu.field))
        finite = np.isfinite(cpu.field)
        tolerance = 1e-9 * (1 + np.abs(cpu.field[finite]).max())
        np.testing.assert_allclose(gpu.field, cpu.field, rtol=0, atol=tolerance)


class SectionsObjects(unittest.TestCase):
    def test_build_and_edit(self):
        s = sphere_sections()
        self.assertEqual(len(s), 5)
        self.assertEqual(s.dimension, 3)
        self.assertEqual(xsr.Sections2.dimension, 2)
        sec = s.sections[0]
        self.assertIsInstance(sec, xsr.Section3)
        self.assertEqual(sec.origin.shape, (3,))
        self.assertEqual(sec.origin.dtype, np.float64)
        self.assertEqual(sec.contours[0].shape, (CIRCLE_POINTS, 3))
        self.assertIsNone(s.domain)
        # in place
        sec.origin[2] = -0.25
        self.assertEqual(s[0].origin[2], -0.25)
        s.sections.append(xsr.Section3((0, 0, 2), (0, 0, 1)))
        self.assertEqual(len(s), 6)
        self.assertEqual(s[5].contours, [])
        s.domain = [(-2, -2, -2), (2, 2, 2)]
        self.assertIsInstance(s.domain, tuple)
        np.testing.assert_array_equal(s.domain[1], [2, 2, 2])
        self.assertIn("Sections3(6 sections, 5 contours", repr(s))

    def test_from_arrays(self):
        s = xsr.Sections3.from_arrays([(0, 0, 0), (0, 0, 1)], [(0, 0, 1), (0, 0, 1)],
                                      [[np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]])], []])
        self.assertEqual(len(s), 2)
        self.assertEqual(len(s[1].contours), 0)
        with self.assertRaises(ValueError):
            xsr.Sections3.from_arrays([(0, 0, 0)], [(0, 0, 1), (0, 0, 1)])
        with self.assertRaisesRegex(ValueError, "section 1, contour 0"):
            xsr.Sections3.from_arrays([(0, 0, 0), (0, 0, 1)], [(0, 0, 1), (0, 0, 1)], [[], [np.zeros((4, 2))]])

    def test_labels(self):
        sq = lambda r: np.array([[-r, -r, 0], [r, -r, 0], [r, r, 0], [-r, r, 0]], float)
        sec = xsr.Section3((0, 0, 0), (0, 0, 1), [sq(2), sq(1)], labels=[1, 2])
        self.assertEqual(sec.labels, [1, 2])
        self.assertEqual(xsr.Section3((0, 0, 0), (0, 0, 1), [sq(2)]).labels, [])
        self.assertIn("labels [1, 2]", repr(sec))
        sec.labels = [np.int64(3), 0]
        self.assertEqual(sec.labels, [3, 0])
        sec.labels = None
        self.assertEqual(sec.labels, [])
        with self.assertRaisesRegex(ValueError, "labels\\[1\\]: label -1"):
            sec.labels = [1, -1]
        with self.assertRaises(TypeError):
            sec.labels = [1, True]
        with self.assertRaises(TypeError):
            sec.labels = [1, 1.0]
        with self.assertRaisesRegex(ValueError, "at least 1"):
            xsr.Section2((0, 0), (0, 1), [np.array([[0, 0], [1, 0]])], labels=[0])
        sec.labels = [1, 2]
        s = xsr.Sections3([sec, xsr.Section3((0, 0, 1), (0, 0, 1), [sq(1) + (0, 0, 1)])])
        with tempfile.TemporaryDirectory() as d:
            for ext in ("json", "csl"):
                path = os.path.join(d, "labels." + ext)
                xsr.write_sections(path, s)
                self.assertEqual([t.labels for t in xsr.read_sections(path)], [[1, 2], [1]])
            sec.labels.append(3)                           # in place: checked when used
            with self.assertRaisesRegex(ValueError, "section 0: 3 labels for 2 contours"):
                xsr.write_sections(os.path.join(d, "bad.json"), s)

    def test_normals(self):
        sq = lambda r: np.array([[-r, -r, 0], [r, -r, 0], [r, r, 0], [-r, r, 0]], float)
        out = lambda r: sq(r) / np.linalg.norm(sq(r), axis=1)[:, None]   # outward at the corners
        sec = xsr.Section3((0, 0, 0), (0, 0, 1), [sq(2), sq(1)[::-1]], normals=[out(2), -out(1)[::-1]])
        self.assertEqual(len(sec.normals), 2)
        self.assertEqual(sec.normals[0].shape, (4, 3))
        self.assertIn("with normals", repr(sec))
        self.assertEqual(xsr.Section3((0, 0, 0), (0, 0, 1), [sq(2)]).normals, [])
        with self.assertRaisesRegex(ValueError, "normals of contour 0"):
            sec.normals = [np.zeros((4, 2))]
        s = xsr.Sections3([sec, xsr.Section3((0, 0, 1), (0, 0, 1), [sq(1) + (0, 0, 1)])])
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "normals.json")
            xsr.write_sections(path, s)
            back = xsr.read_sections(path)
            np.testing.assert_allclose(back[0].normals[1], -out(1)[::-1])
            self.assertEqual(back[1].normals, [])
            with self.assertRaisesRegex(ValueError, "holds no surface normals"):
                xsr.write_sections(os.path.join(d, "normals.csl"), s)
        a = xsr.Sections3.from_arrays([(0, 0, 0)], [(0, 0, 1)], [[sq(2)]], surface_normals=[[out(2)]])
        np.testing.assert_array_equal(a[0].normals[0], out(2))
        with self.assertRaisesRegex(ValueError, "surface_normals: 2 lists of normals for 1 sections"):
            xsr.Sections3.from_arrays([(0, 0, 0)], [(0, 0, 1)], [[sq(2)]], surface_normals=[[out(2)], []])
        # The reconstruction takes them with gradient "surface"; the others say they leave them out.
        r = xsr.reconstruct(s, resolution=16, gradient="surface")
        self.assertGreater(len(r.F), 0)
        r = xsr.reconstruct(s, resolution=16)
        self.assertTrue(any("only gradient 'surface' uses" in w for w in r.warnings))
        sec.normals.append(out(1))                         # in place: checked when used
        with self.assertRaisesRegex(ValueError, "3 lists of surface normals for 2 contours"):
            xsr.reconstruct(s, resolution=16, gradient="surface")

    def test_shape_checks(self):
        with self.assertRaisesRegex(ValueError, "origin"):
            xsr.Section3((0, 0), (0, 0, 1))
        with self.assertRaisesRegex(ValueError, "contour 0"):
            xsr.Section3((0, 0, 0), (0, 0, 1), [np.zeros((3, 2))])
        with self.assertRaises(TypeError):
            xsr.Section3("abc", (0, 0, 1))
        with self.assertRaisesRegex(TypeError, "Section3"):
            xsr.Sections3([xsr.Section2((0, 0), (0, 1))])
        with self.assertRaisesRegex(ValueError, "domain"):
            xsr.Sections2([], domain=((0, 0, 0), (1, 1, 1)))
        # a contour appended in place with the wrong shape is caught when used
        s = disc_sections()
        s[1].contours.append(np.zeros((2, 3)))
        with self.assertRaisesRegex(ValueError, "section 1, contour 1"):
            xsr.reconstruct(s, resolution=16)


class Files(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def assertSameSections(self, a, b, exact=True):
        self.assertEqual(type(a), type(b))
        self.assertEqual(len(a), len(b))
        check = np.testing.assert_array_equal if exact else (lambda x, y: np.testing.assert_allclose(x, y, atol=1e-12))
        for p, q in zip(a, b):
            np.testing.assert_allclose(p.normal, q.normal, rtol=0, atol=1e-15)   # normalised on read
            if exact:
                check(p.origin, q.origin)
            self.assertEqual(len(p.contours), len(q.contours))
            for c, d in zip(p.contours, q.contours):
                if exact:
                    check(c, d)
                else:   # .csl may reverse a contour: same points
                    self.assertEqual(c.shape, d.shape)
                    check(np.sort(c, axis=0), np.sort(d, axis=0))

    def test_json_round_trip_3d(self):
        s = sphere_sections(domain=((-1.5, -1.5, -1.5), (1.5, 1.5, 1.5)))
        xsr.write_sections(self.path("sphere.json"), s)
        t = xsr.read_sections(self.path("sphere.json"))
        self.assertIsInstance(t, xsr.Sections3)
        self.assertEqual(t.source, self.path("sphere.json"))
        self.assertSameSections(s, t)
        np.testing.assert_array_equal(t.domain[0], s.domain[0])
        np.testing.assert_array_equal(t.domain[1], s.domain[1])

    def test_json_round_trip_2d(self):
        s = disc_sections(lines=5)
        xsr.write_sections(self.path("disc.json"), s)
        t = xsr.read_sections(self.path("disc.json"))
        self.assertIsInstance(t, xsr.Sections2)
        self.assertIsNone(t.domain)
        self.assertSameSections(s, t)

    def test_csl_round_trip(self):
        s = sphere_sections()
        xsr.write_sections(self.path("sphere.csl"), s)
        t = xsr.read_sections(self.path("sphere.csl"))
        self.assertSameSections(s, t, exact=False)

    def test_repository_files(self):
        flower = xsr.read_sections(os.path.join(SOURCE_DIR, "docs", "2d", "flower_sections.json"))
        self.assertIsInstance(flower, xsr.Sections2)
        self.assertGreater(len(flower), 0)
        self.assertEqual(flower[0].contours[0].shape, (2, 2))
        cube = xsr.read_sections(os.path.join(SOURCE_DIR, "tests", "fuzz", "corpus", "csl", "cube.csl"))
        self.assertIsInstance(cube, xsr.Sections3)
        self.assertEqual(len(cube), 2)
        self.assertEqual(cube[0].contours[0].shape, (4, 3))

    def test_rtstruct(self):
        corpus = os.path.join(SOURCE_DIR, "tests", "fuzz", "corpus", "rtstruct")
        ball = xsr.read_sections(os.path.join(corpus, "ball.dcm"))
        self.assertIsInstance(ball, xsr.Sections3)
        self.assertEqual(len(ball), 3)
        two = os.path.join(corpus, "two_rois.dcm")
        self.assertEqual(xsr.rtstruct_rois(two), [{"number": 1, "name": "Ring", "contours": 2},
                                                  {"number": 2, "name": "Cut", "contours": 2}])
        ring = xsr.read_sections(two, roi="Ring")
        self.assertEqual(len(ring), 1)                     # two contours on one plane: ring and hole
        self.assertEqual(len(ring[0].contours), 2)
        np.testing.assert_allclose(np.abs(ring[0].normal), (0, 0, 1), atol=1e-15)
        self.assertEqual(len(xsr.read_sections(two, roi=2)), 2)
        both = xsr.read_sections(two)                      # every ROI, each a label: its number
        self.assertEqual([sec.labels for sec in both], [[1, 1, 2], [2]])
        self.assertEqual(ring[0].labels, [])
        with self.assertRaisesRegex(xsr.InputError, "no ROI named or numbered 'Liver'"):
            xsr.read_sections(two, roi="Liver")
        with self.assertRaisesRegex(xsr.InputError, "ROI 'Bad' \\(number 5\\), contour 1: not closed"):
            xsr.read_sections(os.path.join(corpus, "bad.dcm"))
        with self.assertRaises(TypeError):
            xsr.read_sections(two, roi=1.5)
        with self.assertRaisesRegex(xsr.InputError, "roi: an ROI is picked"):
            xsr.read_sections(os.path.join(SOURCE_DIR, "tests", "fuzz", "corpus", "csl", "cube.csl"), roi="Ring")

    def test_bad_files(self):
        with self.assertRaisesRegex(ValueError, "missing.json"):
            xsr.read_sections(self.path("missing.json"))
        with open(self.path("bad.json"), "w") as f:
            f.write('{"dimension": 3, "sections": [{"origin": [0, 0], "normal": [0, 0, 1], "contours": []}]}')
        with self.assertRaisesRegex(xsr.InputError, "section 0"):
            xsr.read_sections(self.path("bad.json"))

    def test_mesh_round_trip(self):
        r = xsr.reconstruct(sphere_sections(), resolution=16)
        xsr.write_mesh(self.path("sphere.off"), r.V, r.F)
        V, F = xsr.read_mesh(self.path("sphere.off"))
        self.assertEqual(V.shape, r.V.shape)
        np.testing.assert_array_equal(F, r.F)
        np.testing.assert_allclose(V, r.V, rtol=1e-15, atol=1e-15)
        with self.assertRaises(ValueError):
            xsr.write_mesh(self.path("bad.off"), r.V, r.F + len(r.V))
        with self.assertRaises(TypeError):
            xsr.write_mesh(self.path("bad.off"), r.V, r.F.astype(float))


class BadInput(unittest.TestCase):
    def test_resolution(self):
        with self.assertRaises(ValueError) as e:
            xsr.reconstruct(disc_sections(), resolution=1)
        self.assertIn("resolution", str(e.exception))
        self.assertIsInstance(e.exception, xsr.InputError)

    def test_options(self):
        s = disc_sections()
        with self.assertRaisesRegex(ValueError, "field.*'bogus'"):
            xsr.reconstruct(s, field="bogus")
        with self.assertRaisesRegex(ValueError, "domain_scale"):
            xsr.reconstruct(s, domain_scale=0.5)
        with self.assertRaisesRegex(ValueError, "max_cells"):
            xsr.reconstruct(s, max_cells=-1)
        with self.assertRaisesRegex(TypeError, "resolution"):
            xsr.reconstruct(s, resolution=16.5)
        with self.assertRaisesRegex(TypeError, "'resolutoin'"):
            xsr.reconstruct(s, resolutoin=16)
        with self.assertRaisesRegex(TypeError, "progress"):
            xsr.reconstruct(s, progress=3)
        with self.assertRaises(TypeError):
            xsr.reconstruct([1, 2, 3])

    def test_contour_off_its_plane(self):
        s = sphere_sections()
        s[1].contours[0][:, 2] += 0.1     # the plane z = 0's circle, lifted off it
        with self.assertRaises(ValueError) as e:
            xsr.reconstruct(s, resolution=16)
        self.assertIn("section 1", str(e.exception))

    def test_defaults(self):
        d = xsr.default_options()
        self.assertEqual(set(d), {"resolution", "field", "gradient", "interpolation", "backend", "sampling", "extraction", "keep_unsupported", "remesh", "far_field_tolerance", "device",
                                  "threads", "spacing", "domain_scale", "max_memory_mib", "max_cells", "plane_tolerance",
                                  "partition_tolerance", "snap", "contour_tolerance", "progress", "warning"})
        self.assertIn("resolution=%r" % d["resolution"], xsr.reconstruct.__doc__)
        # every option is accepted with its default
        r = xsr.reconstruct(disc_sections(), **dict(d, resolution=16))
        self.assertIsInstance(r, xsr.Result2)


class Callbacks(unittest.TestCase):
    def test_progress_from_threads(self):
        calls = []
        lock = threading.Lock()

        def progress(stage, fraction):
            with lock:
                calls.append((stage, fraction, threading.get_ident()))

        r = xsr.reconstruct(sphere_sections(), resolution=24, threads=4, progress=progress)
        self.assertIsInstance(r, xsr.Result3)
        self.assertGreater(len(calls), 0)
        fractions = [f for _, f, _ in calls]
        self.assertTrue(all(0.0 <= f <= 1.0 for f in fractions))
        self.assertEqual(fractions, sorted(fractions))
        self.assertEqual(fractions[-1], 1.0)
        self.assertTrue(all(stage == "interpolation" for stage, _, _ in calls))

    def test_warnings(self):
        seen = []
        s = sphere_sections()
        s.sections.append(xsr.Section3((0, 0, 0.9), (0, 0, 1), [circle((0, 0, 1), 0.9, (1, 0, 0), (0, 1, 0), 8) * 0.1 +
                                                                  np.array([0, 0, 0.81])]))
        r = xsr.reconstruct(s, resolution=16, warning=seen.append)
        self.assertEqual(seen, r.warnings)
        self.assertTrue(any("narrower than the grid spacing" in w for w in r.warnings), r.warnings)

    def test_callback_exception(self):
        def progress(stage, fraction):
            raise KeyError("stop")

        with self.assertRaises(KeyError):
            xsr.reconstruct(sphere_sections(), resolution=16, threads=2, progress=progress)

    def test_other_threads_run(self):
        # the GIL is released during a run: a Python thread makes progress meanwhile
        ticks = []
        stop = threading.Event()

        def tick():
            while not stop.is_set():
                ticks.append(time.perf_counter())
                stop.wait(0.001)

        t = threading.Thread(target=tick)
        t.start()
        try:
            start = time.perf_counter()
            xsr.reconstruct(sphere_sections(), resolution=40, threads=1)
            end = time.perf_counter()
        finally:
            stop.set()
            t.join()
        # ticks while the call ran, not before or after it (a held GIL would allow one at each
        # end, where the call hands it over)
        during = [x for x in ticks if start < x < end]
        self.assertGreater(len(during), 2, (len(ticks), end - start))

    def test_reader_warnings(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "tilted.csl")
            # a vertex 1e-3 off its plane: the reader projects it and warns
            with open(path, "w") as f:
                f.write("CSLC\n1 2\n\n1 3 1 0 0 1 0\n\n0 0 0\n1 0 0\n0 1 0.001\n\n3 1 0 1 2\n")
            seen = []
            xsr.read_sections(path, warning=seen.append)
            self.assertEqual(len(seen), 1, seen)
            with warnings.catch_warnings(record=True) as w:
                warnings.simplefilter("always")
                xsr.read_sections(path)
            self.assertEqual(len(w), 1)


if __name__ == "__main__":
    program = unittest.main(exit=False, verbosity=2)
    result = program.result
    ok = result.wasSuccessful()
    print("test_xsr.py: %d tests, %d failures, %d errors, %d skipped: %s" %
          (result.testsRun, len(result.failures), len(result.errors), len(result.skipped), "OK" if ok else "FAILED"))
    sys.exit(0 if ok else 1)
