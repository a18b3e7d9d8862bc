"""The binary layouts of OpenSees that the shim knows, and the openseespylinux releases
that have them (docs/opensees.md, "Supported releases").

A *layout* is what the shim's declarations (src/ops_min_abi.h, compiled with
``-DLRBOS_LAYOUT=<id>``) reproduce of the host: the host's ``Element`` vtable, entry by
entry, as ``tools/dump_vtable.py --layout`` prints it (its primary table: the virtuals of
TaggedObject, DomainComponent and Element in the host's slot order; then its MovableObject
secondary table), plus the data layout that the runtime ABI guard probes (class sizes and
member offsets, summarised in ``summary``). The build compiles one shim per layout
(``liblrb_opensees.<name>.so``); the loader takes the layout of the installed
openseespylinux release from :data:`RELEASES`, loads that shim and runs the ABI guard,
which compares every slot and offset with the loaded host: a wrong entry here is refused,
it cannot give wrong forces.

Adding a release: ``python ffi/opensees/tools/dump_vtable.py --match
<site-packages>/openseespylinux/opensees.so`` names the known layout it has (or prints how
it differs); add the release below and run ``ffi/opensees/test_all_versions.sh``.

Plain data, read by the package's loader, the build backend and the tool (by path: no
openseespy needed). Keep it small: one line per release.
"""

from __future__ import annotations

from typing import NamedTuple


class Layout(NamedTuple):
    id: int                          # LRBOS_LAYOUT the shim is compiled with
    summary: str                     # the data layout the guard probes, in words
    element_vtable: tuple[str, ...]  # _ZTV7Element, as dump_vtable.py --layout prints it


LAYOUTS = {
    "v1": Layout(
        id=1,
        summary="Element 45 virtual slots + MovableObject 10, sizeof(Element) 104, "
                "ElementResponse 80 bytes",
        element_vtable=(
            '0',
            'typeinfo for Element',
            '0',
            '0',
            '__cxa_pure_virtual',
            'DomainComponent::setDomain(Domain*)',
            'DomainComponent::getDomain() const',
            'Element::displaySelf(Renderer&, int, float, char const**, int)',
            '__cxa_pure_virtual',
            '__cxa_pure_virtual',
            '__cxa_pure_virtual',
            '__cxa_pure_virtual',
            'Element::getCharacteristicLength()',
            'Element::commitState()',
            '__cxa_pure_virtual',
            'Element::revertToStart()',
            'Element::update()',
            'Element::isSubdomain()',
            '__cxa_pure_virtual',
            '__cxa_pure_virtual',
            'Element::getDamp()',
            'Element::getMass()',
            'Element::getGeometricTangentStiff()',
            'Element::zeroLoad()',
            'Element::addLoad(ElementalLoad*, double)',
            'Element::addLoad(ElementalLoad*, Vector const&)',
            'Element::addInertiaLoadToUnbalance(Vector const&)',
            'Element::setRayleighDampingFactors(double, double, double, double)',
            'Element::setDamping(Domain*, Damping*)',
            '__cxa_pure_virtual',
            'Element::getResistingForceIncInertia()',
            'Element::setResponse(char const**, int, OPS_Stream&)',
            'Element::getResponse(int, Information&)',
            'Element::getResponseSensitivity(int, int, Information&)',
            'Element::addInertiaLoadSensitivityToUnbalance(Vector const&, bool)',
            'Element::getResistingForceSensitivity(int)',
            'Element::getTangentStiffSensitivity(int)',
            'Element::getInitialStiffSensitivity(int)',
            'Element::getCommittedStiffSensitivity(int)',
            'Element::getDampSensitivity(int)',
            'Element::getMassSensitivity(int)',
            'Element::commitSensitivity(int, int)',
            'Element::addResistingForceToNodalReaction(int)',
            'Element::storePreviousK(int)',
            'Element::getPreviousK(int)',
            'Element::onActivate()',
            'Element::onDeactivate()',
            '-16',
            'typeinfo for Element',
            '0',
            '0',
            'MovableObject::getClassType() const',
            '__cxa_pure_virtual',
            '__cxa_pure_virtual',
            'MovableObject::setParameter(char const**, int, Parameter&)',
            'MovableObject::updateParameter(int, Information&)',
            'MovableObject::activateParameter(int)',
            'MovableObject::setVariable(char const*, Information&)',
            'MovableObject::getVariable(char const*, Information&)',
        ),
    ),
}
"""Known layouts by name."""

RELEASES = {
    # openseespylinux version: layout   (OpenSees version the wheel reports)
    "3.5.1.12": "v1",  # 3.5.1
    "3.6.0.2": "v1",   # 3.6.0
    "3.6.0.3": "v1",   # 3.6.0
    "3.7.0.1": "v1",   # 3.7.0
    "3.7.0.3": "v1",   # 3.7.0
    "3.7.0.4": "v1",   # 3.7.0
    "3.7.0.6": "v1",   # 3.7.0
    "3.7.1.2": "v1",   # 3.7.1
}
"""Supported openseespylinux releases and their layouts: every release PyPI serves for
Python 3.11 from 3.5.1.12 on, each tested by ffi/opensees/test_all_versions.sh.
3.8.0.0a1 has layout v1's vtable too but is not listed: its opensees.so needs glibc 2.38
and cannot be imported on Debian 12 (glibc 2.36), so it is untested (docs/opensees.md)."""

OLDEST = "3.5.1.12"
NEWEST = "3.7.1.2"
"""The releases CI (ffi/opensees/ci.sh) tests on every run."""
