"""The simulator's sensor topics cost nothing while nobody subscribes to them
(flight_sim.nodes.sensors_publisher.SensorPublisher.publish): no truth, no geodetic position, no
measurement.  Before, every frame computed all three for nobody (~10 µs of the simulator's frame
in b747_cruise, part of the lockstep slow-down 828f039 -> f867691); the values published when
someone does subscribe are those of the seed and sample index either way (test_sensors.py).

Publishers and suite are stand-ins (no ROS): the test counts what ``publish`` asks of them.
"""

from types import SimpleNamespace

import pytest

pytest.importorskip("rclpy", reason="sensors_publisher imports the ROS message types")

from flight_sim.nodes.sensors_publisher import TOPICS, SensorPublisher  # noqa: E402


class _Pub:
    def __init__(self, subscribers):
        self.subscribers = subscribers
        self.published = 0

    def get_subscription_count(self):
        return self.subscribers

    def publish(self, _msg):
        self.published += 1


class _Suite:
    def __init__(self, parts):
        self.spec = SimpleNamespace(parts=dict.fromkeys(parts, {}), due=lambda t_ns: ())
        self.measured = 0

    def measure(self, t_ns, truth, wanted):
        self.measured += 1
        return {}


def _publisher(subscribed):
    parts = ("baro", "gnss", "mag")
    pub = SensorPublisher.__new__(SensorPublisher)
    pub.suite = _Suite(parts)
    pub.geodetic_calls = 0

    def geodetic(_x):
        pub.geodetic_calls += 1
        return 0.5, 0.1, 1000.0

    pub.geodetic = geodetic
    pub.pubs = {t: _Pub(1 if t in subscribed else 0) for p in parts for t in TOPICS[p]}
    pub._pubs_by_sensor = tuple((p, tuple(pub.pubs[t] for t in TOPICS[p])) for p in parts)
    return pub


def _sim():
    out = SimpleNamespace(airspeed_mps=250.0, alpha_rad=0.05, beta_rad=0.0, mach=0.8)
    sim = SimpleNamespace(x=[0.0] * 13, specific_force_frd=lambda: (0.0, 0.0, -9.8))
    return sim, out


def test_nothing_is_computed_while_no_sensor_topic_has_a_subscriber():
    pub = _publisher(subscribed=())
    sim, out = _sim()
    assert pub.wanted() == set()
    pub.publish(0, sim, out)
    assert pub.suite.measured == 0 and pub.geodetic_calls == 0


def test_a_subscribed_topic_makes_its_sensor_wanted_and_measured():
    pub = _publisher(subscribed=("sensors/gnss/vel",))  # the GNSS's second topic is enough
    sim, out = _sim()
    assert pub.wanted() == {"gnss"}
    pub.publish(0, sim, out)
    assert pub.suite.measured == 1 and pub.geodetic_calls == 1
