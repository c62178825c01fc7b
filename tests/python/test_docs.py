"""Every public class, function and method of the package has a docstring."""

import inspect

import m16ib


def _public(obj):
    for name, value in vars(obj).items():
        if not name.startswith("_"):
            yield name, value


def test_every_public_name_has_a_docstring():
    missing = []
    for name in m16ib.__all__:
        value = getattr(m16ib, name)
        if inspect.isclass(value) or inspect.isroutine(value) or inspect.ismodule(value):
            if not (value.__doc__ or "").strip():
                missing.append(name)
        if inspect.isclass(value):
            for attr, member in _public(value):
                if callable(member) or isinstance(member, (property, staticmethod, classmethod)) or inspect.isgetsetdescriptor(member):
                    doc = getattr(member, "__doc__", None) or ""
                    if not doc.strip():
                        missing.append(f"{name}.{attr}")
    assert not missing, f"no docstring: {missing}"


def test_the_robot_class_says_what_it_is():
    # The class docstring is the class's own, not a helper's.
    assert "serial arm" in m16ib.Robot.__doc__
