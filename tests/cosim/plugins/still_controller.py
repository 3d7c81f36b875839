"""A test-only controller added through the registry: every joint held at 0.3 rad.

One file, one registration, as ``docs/cosim.md`` shows; ``python -m cosim.run ybot
--plugin still_controller --controller still`` then runs it.
"""

from cosim import CONTROLLERS, FunctionComponent, Port

HOLD_RAD = 0.3


def build(ctx):
    """Add a component holding every joint of ``ctx.names`` at :data:`HOLD_RAD`."""
    n = len(ctx.names)
    ctx.master.add(
        FunctionComponent(
            "controller",
            ctx.control_step,
            lambda t, dt, u: None,
            outputs=[Port("u", n, "rad", "servo set-points")],
            initial={"u": HOLD_RAD},
        )
    )
    ctx.master.connect("controller.u", f"{ctx.plant}.q_ref")
    ctx.master.record("controller.u")
    return {"hold_rad": HOLD_RAD}


CONTROLLERS.register("still", build)
