"""Point clouds, depth images and pictures through the Python client and a real frogger-server
on 127.0.0.1: register_point_cloud / register_depth build the proto's point_cloud / depth
sources (the server's report counts the points the client sent and bounds the shape where the
synthetic sensor saw it), bad arrays are refused before any RPC naming the field and the index,
and render (sync and asyncio) returns a PNG of the requested size — or UNIMPLEMENTED on a build
without MuJoCo/OSMesa (FROGGER_WITH_RENDER, from CMake)."""

import asyncio
import os
import sys
import unittest

import grpc
import numpy as np

import frogger_client as fc
from frogger_test_support import ServerProcess, main

FAST_GRID = {"grid_resolution": 24}
CENTER = np.array([0.03, -0.02, 0.30])  # the sphere seen by the synthetic depth camera
RADIUS = 0.05


def build_can_render() -> bool:
    value = os.environ.get("FROGGER_WITH_RENDER")
    if value not in ("0", "1"):
        raise RuntimeError(f"FROGGER_WITH_RENDER is '{value}', expected 0 or 1 (set by CMake)")
    return value == "1"


def fibonacci_sphere(n: int, radius: float) -> np.ndarray:
    """n points spread evenly over a sphere of `radius` at the origin."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    phi = np.pi * (1.0 + 5 ** 0.5) * i
    r = np.sqrt(1.0 - z * z)
    return radius * np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def sphere_depth(width=80, height=60, f=100.0):
    """A depth image (m) of the sphere CENTER, RADIUS from a camera at the origin looking
    along +z (X_WC = identity), and its K: ray (u, v) hits at z = t with p = t ((u - cx)/fx,
    (v - cy)/fy, 1); 0 where the ray misses."""
    cx, cy = (width - 1) / 2.0, (height - 1) / 2.0
    u, v = np.meshgrid(np.arange(width), np.arange(height))
    d = np.stack([(u - cx) / f, (v - cy) / f, np.ones_like(u, dtype=float)], axis=-1)
    a = (d * d).sum(-1)
    b = -2.0 * (d @ CENTER)
    c = CENTER @ CENTER - RADIUS ** 2
    disc = b * b - 4 * a * c
    t = np.where(disc > 0, (-b - np.sqrt(np.maximum(disc, 0.0))) / (2 * a), 0.0)
    K = np.array([[f, 0.0, cx], [0.0, f, cy], [0.0, 0.0, 1.0]])
    return t.astype(np.float32), K


class ObservationTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(threads=2)
        cls.client = fc.Client(cls.server.address, timeout=60.0)
        try:
            cls.client.wait_for_ready(timeout=20.0)
            cls.robot = cls.client.robot("allegro_rh")
        except BaseException:
            cls.server.kill()
            raise

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop_cleanly()

    def test_point_cloud_with_and_without_normals(self):
        points = fibonacci_sphere(400, 0.04)
        with_normals = self.client.register_point_cloud(points, points / 0.04, options=FAST_GRID)
        report = with_normals.message.report.point_cloud
        self.assertEqual(report.input_points, 400)
        self.assertFalse(report.normals_estimated)
        np.testing.assert_allclose(with_normals.aabb_min, [-0.04] * 3, atol=0.006)
        np.testing.assert_allclose(with_normals.aabb_max, [0.04] * 3, atol=0.006)
        again = self.client.register_point_cloud(points, points / 0.04, options=FAST_GRID)
        self.assertEqual(again.id, with_normals.id)
        self.assertTrue(again.already_registered)
        # Normals estimated and signed toward the camera where it saw the points, propagated
        # over the far half it could not see: the whole sphere comes back (signing every normal
        # toward the camera turned the far half inward and the cloud was refused as empty).
        estimated = self.client.register_point_cloud(points, viewpoints=[0.0, 0.0, 0.5],
                                                     options=FAST_GRID)
        self.assertTrue(estimated.message.report.point_cloud.normals_estimated)
        self.assertNotEqual(estimated.id, with_normals.id)
        np.testing.assert_allclose(estimated.aabb_min, [-0.04] * 3, atol=0.006)
        np.testing.assert_allclose(estimated.aabb_max, [0.04] * 3, atol=0.006)
        # The reconstructed object serves a refinement like any other.
        results = self.client.refine(self.robot, with_normals, self.robot.nominal_q,
                                     options={"max_evaluations": 20})
        self.assertEqual(len(results), 1)

    def test_depth_image_back_projects_where_the_camera_saw(self):
        depth, K = sphere_depth()
        seen = int((depth > 0).sum())
        obj = self.client.register_depth(depth, K, np.eye(4), options=FAST_GRID)
        report = obj.message.report.point_cloud
        self.assertEqual(report.input_points, seen)
        self.assertEqual(report.viewpoints, 1)
        # The visible cap is centred on the sphere's x, y (an image read transposed or flipped
        # would move it by 4 cm or more) and spans about its diameter (the single view's closed
        # surface is coarse at grid 24: 4 mm cells); its front is RADIUS before the centre.
        np.testing.assert_allclose(0.5 * (obj.aabb_min[:2] + obj.aabb_max[:2]), CENTER[:2],
                                   atol=0.006)
        np.testing.assert_allclose(obj.aabb_max[:2] - obj.aabb_min[:2], 2 * RADIUS, atol=0.02)
        self.assertAlmostEqual(obj.aabb_min[2], CENTER[2] - RADIUS, delta=0.006)
        # A mask keeps only the pixels it marks; two views are two viewpoints.
        mask = np.zeros(depth.shape, dtype=bool)
        mask[:, : depth.shape[1] // 2] = True
        half = self.client.register_depth(depth, K, np.eye(4), mask=mask, options=FAST_GRID)
        self.assertEqual(half.message.report.point_cloud.input_points,
                         int((depth[mask] > 0).sum()))
        X_WC = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))  # (p, quaternion) works like a matrix
        two = self.client.register_depth([depth, depth], [K, K], [np.eye(4), X_WC],
                                         options=FAST_GRID)
        self.assertEqual(two.message.report.point_cloud.viewpoints, 2)

    def test_bad_arrays_are_refused_naming_the_field_and_index(self):
        points = fibonacci_sphere(200, 0.04)
        broken = points.copy()
        broken[17, 1] = np.nan
        cases = [
            (lambda: self.client.register_point_cloud(points[:, :2]), r"^points: expected .*\(N, 3\)"),
            (lambda: self.client.register_point_cloud(broken), r"^points\[17\]: .* not finite"),
            (lambda: self.client.register_point_cloud(points, points[:10]),
             r"^normals: expected 200 rows"),
            (lambda: self.client.register_point_cloud(points, np.zeros_like(points)),
             r"^normals\[0\]: zero length"),
            (lambda: self.client.register_point_cloud(points, viewpoints=np.zeros((65, 3))),
             r"^viewpoints: at most 64"),
            (lambda: self.client.register_point_cloud(points, viewpoints=[0, 0, 1],
                                                      view_of_point=np.full(200, 1)),
             r"^view_of_point\[0\]: 1 is not an index"),
        ]
        depth, K = sphere_depth()
        negative = depth.copy()
        negative[10, 3] = -0.2
        skewed = K.copy()
        skewed[0, 1] = 0.5
        not_rigid = np.eye(4)
        not_rigid[0, 0] = 2.0
        cases += [
            (lambda: self.client.register_depth(negative, K, np.eye(4)),
             r"^views\[0\]\.depth\[803\] \(row 10, column 3\): -0\.2.* negative"),
            (lambda: self.client.register_depth(depth, skewed, np.eye(4)), r"^views\[0\]\.K: .*no skew"),
            (lambda: self.client.register_depth(depth, K, not_rigid),
             r"^views\[0\]\.X_WC: .* not a rotation"),
            (lambda: self.client.register_depth([depth, depth], [K], [np.eye(4)] * 2),
             r"^K: expected 2"),
            (lambda: self.client.register_depth(depth, K, np.eye(4), mask=np.ones((3, 3))),
             r"^views\[0\]\.mask: expected shape"),
        ]
        for call, pattern in cases:
            with self.subTest(pattern=pattern):
                with self.assertRaisesRegex(ValueError, pattern):
                    call()
        # Too few points is the server's rule: INVALID_ARGUMENT naming the field.
        with self.assertRaises(fc.FroggerError) as raised:
            self.client.register_point_cloud(points[:10])
        self.assertEqual(raised.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("point_cloud", raised.exception.details)


class RenderTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(threads=2)

    @classmethod
    def tearDownClass(cls):
        cls.server.stop_cleanly()

    def check_picture(self, picture, width, height):
        self.assertEqual(picture.png[:8], b"\x89PNG\r\n\x1a\n")
        self.assertEqual(int.from_bytes(picture.png[16:20], "big"), width)
        self.assertEqual(int.from_bytes(picture.png[20:24], "big"), height)
        self.assertEqual((picture.width, picture.height), (width, height))
        self.assertEqual(len(picture.grasp.message.contacts), 4)

    def test_render_sync_and_async(self):
        with fc.Client(self.server.address, timeout=60.0) as client:
            client.wait_for_ready(timeout=20.0)
            q = client.robot("allegro_rh").nominal_q
            with self.assertRaisesRegex(ValueError, r"^grasp\.q\[2\]: nan is not finite"):
                client.render("allegro_rh", "sphere", np.where(np.arange(q.size) == 2, np.nan, q))
            with self.assertRaisesRegex(ValueError, r"^grasp\.q: expected 22 values"):
                client.render("allegro_rh", "sphere", q[:-1])
            if not build_can_render():
                with self.assertRaises(fc.FroggerError) as raised:
                    client.render("allegro_rh", "sphere", q, width=32, height=32)
                self.assertEqual(raised.exception.code, grpc.StatusCode.UNIMPLEMENTED)
                self.assertIn("OSMesa", raised.exception.details)
            else:
                picture = client.render("allegro_rh", "sphere", q)  # 2 × 2 views of 480 × 360
                self.check_picture(picture, 960, 720)
                self.assertIn("960×720", repr(picture))
            with self.assertRaises(fc.FroggerError) as raised:
                client.render("allegro_rh", "sphere", q, width=4096)
            self.assertEqual(raised.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
            self.assertIn("view_width", raised.exception.details)

        async def asynchronous():
            async with fc.AsyncClient(self.server.address, timeout=60.0) as client:
                await client.wait_for_ready(timeout=20.0)
                try:
                    return await client.render("allegro_rh", "sphere", q, width=32, height=32,
                                               columns=4)
                except fc.FroggerError as error:
                    return error

        answer = asyncio.run(asynchronous())
        if build_can_render():
            self.check_picture(answer, 128, 32)
        else:
            self.assertEqual(answer.code, grpc.StatusCode.UNIMPLEMENTED)


if __name__ == "__main__":
    sys.exit(main())
