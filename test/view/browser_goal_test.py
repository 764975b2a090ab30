#!/usr/bin/env python3
"""A goal clicked on p3view's page reaches a real daemon, and its answers come back to the page.

Inside a private network namespace (unshare -n, multicast routed on its loopback): p3dxd
serving the simulated fifth floor in real time (config/service.yaml, with a fresh operator key
listed), p3view live with that key, and headless Chromium on the page (cdp.py). The test
presses the page's `goal` button and drags on the map from the point 1.5 m ahead of the robot
towards the east (a goal with a heading), as a user's mouse would, then checks the whole path:
the page says the command was sent, the daemon starts a mission to that point (its log), the
page shows the daemon's `accepted`, the mode `tracking`, then `done goal_reached` with the
robot at the goal, and no script error. Keeps p3view_MODE.png in OUTDIR.
MODE fleet: two daemons, alpha (in the lab) and bravo (in the corridor), on one page
(p3view --robot alpha,bravo): the page shows both, a click on bravo's footprint selects it,
the goal goes to bravo alone (alpha's daemon starts no mission, its robot stays idle).
Exit 77 (skipped) without chromium or namespaces.
Usage: browser_goal_test.py P3VIEW P3DXD P3CMD SOURCE_DIR OUTDIR [goal|fleet]
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cdp  # noqa: E402

SKIP = 77
# A person standing and a box in the north corridor, out of every robot's way: the page draws
# them from P3DX_SIM_TRUTH.
SIM_PEOPLE = "sim.people=[{from: [20.0, 19.5], to: [20.0, 19.5], speed: 0}]"
SIM_OBSTACLES = "sim.obstacles=[{at: [25.0, 19.9], length: 1.5, width: 0.5}]"

# Each robot: name, initial pose (None: config/service.yaml's, in the lab facing its door), and
# the goal 1.5 m ahead of it that the test clicks when it is the robot commanded.
ROBOTS = {
    "goal": [("p3dx", None, (10.5, 7.5))],
    "fleet": [("alpha", None, (10.5, 7.5)), ("bravo", "[14.0, 5.5, 0]", (15.5, 5.5))],
}


def enter_namespace():
    if os.environ.get("P3VIEW_IN_NETNS"):
        for cmd in (["ip", "link", "set", "lo", "up"], ["ip", "link", "set", "lo", "multicast", "on"],
                    ["ip", "route", "add", "224.0.0.0/4", "dev", "lo"]):
            subprocess.run(cmd, check=True)
        return
    if subprocess.run(["unshare", "-n", "true"], stderr=subprocess.DEVNULL).returncode != 0:
        print("SKIP: unshare -n is not permitted here")
        sys.exit(SKIP)
    os.environ["P3VIEW_IN_NETNS"] = "1"
    os.execvp("unshare", ["unshare", "-n", sys.executable] + sys.argv)


def main():
    p3view, p3dxd, p3cmd, source, out = sys.argv[1:6]
    mode = sys.argv[6] if len(sys.argv) > 6 else "goal"
    robots = ROBOTS[mode]
    target, _, goal_xy = robots[-1]  # the robot commanded
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("SKIP: chromium is not installed (scripts/setup installs it)")
        return SKIP
    enter_namespace()
    os.makedirs(out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="p3view_goal_")
    procs = []
    try:
        key = os.path.join(work, "operator")
        subprocess.run([p3cmd, "keygen", key], check=True, stdout=subprocess.DEVNULL)
        daemons, logs = {}, {}
        for name, pose, _ in robots:
            logs[name] = open(os.path.join(work, "daemon_%s.log" % name), "w+")
            args = [p3dxd, "--config", os.path.join(source, "config/service.yaml"),
                    "--set", "commands.keys=[%s.pub]" % key, "--set", "control.v_ref=0.5",
                    "--set", "robot.name=" + name]
            if pose:
                args += ["--set", "initial_pose=" + pose]
            args += ["--set", SIM_PEOPLE, "--set", SIM_OBSTACLES]
            daemons[name] = subprocess.Popen(args, stdout=logs[name], stderr=subprocess.STDOUT)
            procs.append(daemons[name])
        daemon_log = logs[target]
        view_out = open(os.path.join(work, "p3view.out"), "w+")
        view_err = open(os.path.join(work, "p3view.err"), "w+")
        view = subprocess.Popen(
            [p3view, "--key", key, "--map", os.path.join(source, "maps/fifth_floor.yaml"),
             "--robot", ",".join(name for name, _, _ in robots), "--listen", "127.0.0.1:0",
             "--duration", "240"], stdout=view_out, stderr=view_err)
        procs.append(view)
        url = None
        for _ in range(100):
            view_out.seek(0)
            m = re.search(r"http://127\.0\.0\.1:\d+/", view_out.read())
            if m:
                url = m.group(0)
                break
            if view.poll() is not None:
                break
            time.sleep(0.1)
        if not url:
            view_err.seek(0)
            print("FAIL: p3view printed no URL: " + view_err.read())
            return 1

        browser = cdp.Browser(chromium, os.path.join(work, "profile"), 900, 700,
                              log=open(os.path.join(work, "chromium.err"), "w"))
        try:
            browser.goto(url)
            names = [name for name, _, _ in robots]
            browser.wait_for("document.getElementById('access').textContent === "
                             "'commands enabled' && %s.every(n => S.robots[n] && "
                             "S.robots[n].state && S.robots[n].state.pose && S.robots[n].status "
                             "&& S.robots[n].status.mode === 'idle')" % json.dumps(names),
                             60, "the page shows the idle daemons with commands enabled")
            print("ok: the page shows %s idle, commands enabled" % ", ".join(names))
            sim = browser.wait_for("S.robots[%s].sim" % json.dumps(target), 10,
                                   "the simulation truth on the page")
            if sim["people"][:2] != [20.0, 19.5] or sim["boxes"] != [25.0, 19.9, 0, 1.5, 0.5]:
                raise cdp.CdpError("the simulation truth on the page is %r" % (sim,))
            print("ok: the page has the simulator's person and box")
            prefix = ""
            if len(robots) > 1:
                prefix = target + " "
                browser.click_element("#fit")  # both robots in view, the view stays still
                bx, by = browser.evaluate("toScreen(...S.robots[%s].state.pose.slice(0, 2))"
                                          % json.dumps(target))
                browser.click(bx, by)  # on its footprint
                browser.wait_for("S.sel === %s && document.getElementById('robot-select')"
                                 ".value === S.sel" % json.dumps(target), 5,
                                 "a click on %s's footprint selects it" % target)
                print("ok: a click on %s's footprint selects it" % target)
            browser.click_element("#goal")
            x0, y0 = browser.evaluate("toScreen(%r, %r)" % goal_xy)
            browser.drag(x0, y0, x0 + 60, y0)  # towards +x: heading 0
            browser.wait_for("S.said.includes(%s)" % json.dumps(prefix + "goto sent"), 10,
                             "the page says the goal was sent")
            print("ok: the page says: %sgoto sent" % prefix)
            goal = browser.evaluate("S.robots[%s].goal" % json.dumps(target))
            if not goal or goal[2] is None or abs(goal[2]) > 0.05:
                raise cdp.CdpError("the drag gave the goal %r, not heading 0" % (goal,))
            print("ok: the goal sent with the dragged heading %.3f rad" % goal[2])

            def daemon_says(pattern):
                daemon_log.seek(0)
                return re.search(pattern, daemon_log.read())

            accepted = browser.wait_for(
                "S.said.find(m => m.startsWith(%s) && /goto: (accepted|rejected)/.test(m))"
                % json.dumps(prefix), 20, "the daemon's answer shown")
            if not accepted.startswith(prefix + "goto: accepted"):
                raise cdp.CdpError("the daemon did not accept the goal: " + accepted)
            print("ok: the page shows " + accepted)
            m = daemon_says(r"mission \d+: goto to \((-?[\d.]+), (-?[\d.]+)\)")
            if not m:
                raise cdp.CdpError("the daemon logged no mission for the goal")
            gx, gy = float(m.group(1)), float(m.group(2))
            if math.hypot(gx - goal_xy[0], gy - goal_xy[1]) > 0.05:
                raise cdp.CdpError("the daemon's goal (%g, %g) is not the clicked %r"
                                   % (gx, gy, goal_xy))
            print("ok: the daemon drives to the clicked point (%.2f, %.2f)" % (gx, gy))
            browser.wait_for("document.getElementById('mode').textContent === 'tracking' || "
                             "S.said.some(m => m.startsWith(%s))"
                             % json.dumps(prefix + "goto: done"),
                             20, "the page shows the robot tracking")
            print("ok: the page shows mode tracking")
            done = browser.wait_for(
                "S.said.find(m => m.startsWith(%s) && /goto: (done|failed)/.test(m))"
                % json.dumps(prefix), 90, "the mission's end shown")
            if not done.startswith(prefix + "goto: done goal_reached"):
                raise cdp.CdpError("the goal was not reached: " + done)
            print("ok: the page shows " + done)
            pose = browser.evaluate("S.robots[%s].state.pose" % json.dumps(target))
            if math.hypot(pose[0] - goal_xy[0], pose[1] - goal_xy[1]) > 0.2:
                raise cdp.CdpError("the page's robot at %r, not at the goal %r" % (pose, goal_xy))
            heading = math.atan2(math.sin(pose[2]), math.cos(pose[2]))
            print("ok: the page's robot at the goal (%.2f, %.2f, %.2f rad)"
                  % (pose[0], pose[1], heading))
            avoid = browser.wait_for("S.robots[%s].avoidance && "
                                     "document.getElementById('avoid').textContent" % json.dumps(target),
                                     5, "the avoidance step's state on the page")
            print("ok: the panel shows the avoidance step: " + avoid)
            for name, _, _ in robots[:-1]:  # the others did not move
                logs[name].seek(0)
                if re.search(r"mission \d+:", logs[name].read()):
                    raise cdp.CdpError("%s's daemon started a mission too" % name)
                if browser.evaluate("S.robots[%s].status.mode" % json.dumps(name)) != "idle":
                    raise cdp.CdpError("%s is not idle on the page" % name)
                print("ok: %s stayed idle" % name)
            errors = browser.evaluate("document.body.dataset.errors")
            if errors != "0":
                raise cdp.CdpError("the page counted %s script errors" % errors)
            print("ok: no script error")
            browser.screenshot(os.path.join(out, "p3view_%s.png" % mode))
        except cdp.CdpError as e:
            print("FAIL: %s" % e)
            try:
                browser.screenshot(os.path.join(out, "p3view_%s.png" % mode))
            except cdp.CdpError:
                pass
            daemon_log.seek(0)
            print("--- daemon\n" + daemon_log.read()[-3000:])
            return 1
        finally:
            browser.close()
        view.terminate()
        view.wait(timeout=20)
        view_err.seek(0)
        counters = view_err.read()
        if " 0 bad requests" not in counters:
            print("FAIL: p3view: " + counters)
            return 1
        for name, daemon in daemons.items():
            daemon.terminate()
            if daemon.wait(timeout=30) != 0:
                logs[name].seek(0)
                print("FAIL: %s's daemon did not end cleanly on SIGTERM:\n" % name
                      + logs[name].read()[-3000:])
                return 1
        print("ok: p3view and the daemon ended cleanly")
        return 0
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
