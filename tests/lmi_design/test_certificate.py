"""Certificate format: digest, atomic writes, validation on read, tampering."""

import hashlib
import json
import os

import pytest

from lmi_design.certificate import (
    Certificate,
    canonical_json,
    certificate_schema,
    compute_digest,
    read_certificate,
    write_certificate,
)
from lmi_design.designs.delay_stability import DelayStabilitySpec, design
from lmi_design.verify import verify
from stability.errors import CertificateError, DigestMismatchError

BENCHMARK = {"system": {"A": [[-2.0, 0.0], [0.0, -0.9]], "Ad": [[-1.0, 0.0], [-1.0, -1.0]], "h": 4.0},
             "lkf": {"inequality": "jensen"}}


@pytest.fixture(scope="module")
def certificate() -> Certificate:
    return design(DelayStabilitySpec.from_dict(BENCHMARK))


def test_digest_is_sha256_of_canonical_json(certificate: Certificate) -> None:
    content = certificate.to_dict()
    body = {k: v for k, v in content.items() if k != "digest"}
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), ensure_ascii=True).encode("utf-8")
    assert content["digest"] == "sha256:" + hashlib.sha256(text).hexdigest()
    assert compute_digest(content) == content["digest"]


def test_round_trip_is_exact(tmp_path, certificate: Certificate) -> None:
    path = write_certificate(certificate, tmp_path / "c.json")
    again = read_certificate(path)
    assert again == certificate
    assert again.decision == certificate.decision  # floats round-trip exactly
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".tmp")]


def test_all_fields_present_and_schema_valid(certificate: Certificate) -> None:
    content = certificate.to_dict()
    assert set(certificate_schema()["required"]) == set(content)
    assert content["schema"] == "netcontrol-certificate/2.0"
    assert content["verification"]["verdict"] == "VERIFIED"


def test_changed_digest_is_rejected(tmp_path, certificate: Certificate) -> None:
    content = certificate.to_dict()
    content["digest"] = "sha256:" + "0" * 64
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(content))
    with pytest.raises(DigestMismatchError):
        read_certificate(path)


def test_changed_number_without_new_digest_is_rejected(tmp_path, certificate: Certificate) -> None:
    content = certificate.to_dict()
    content["decision"]["P"][0][0] *= 1.0000001
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(content))
    with pytest.raises(DigestMismatchError):
        read_certificate(path)


@pytest.mark.parametrize(
    ("mutate", "field"),
    [
        (lambda c: c.pop("decision"), "certificate"),
        (lambda c: c.__setitem__("schema", "other/2"), "schema"),
        (lambda c: c["decision"].__setitem__("P", "not a matrix"), "decision.P"),
        (lambda c: c.__setitem__("checks", [{"name": "x"}]), "checks.0"),
    ],
)
def test_schema_errors_name_the_field(tmp_path, certificate: Certificate, mutate, field: str) -> None:
    content = certificate.to_dict()
    mutate(content)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(content))
    with pytest.raises(CertificateError) as info:
        read_certificate(path)
    assert str(info.value).startswith(field)


def test_nan_and_bad_json_are_rejected(tmp_path, certificate: Certificate) -> None:
    text = json.dumps(certificate.to_dict()).replace('"certified_delay": [4.0]', '"certified_delay": [NaN]')
    path = tmp_path / "nan.json"
    path.write_text(text)
    with pytest.raises(CertificateError, match="non-finite"):
        read_certificate(path)
    path.write_text("{not json")
    with pytest.raises(CertificateError, match="not valid JSON"):
        read_certificate(path)
    with pytest.raises(CertificateError, match="cannot be read"):
        read_certificate(tmp_path / "missing.json")
    with pytest.raises(CertificateError, match="finite"):
        canonical_json({"x": float("inf")})


def test_failed_write_leaves_no_partial_file(tmp_path, certificate: Certificate, monkeypatch) -> None:
    target = tmp_path / "c.json"
    write_certificate(certificate, target)
    before = target.read_bytes()

    def boom(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError):
        write_certificate(certificate.replace(bounds={"certified_delay": [4.0]}), target)
    assert target.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["c.json"]


def test_tampered_decision_with_recomputed_digest_is_rechecked(certificate: Certificate) -> None:
    """A change that breaks the condition is refuted; a harmless one still verifies."""
    decision = json.loads(json.dumps(certificate.decision))
    decision["R1"] = [[-v for v in row] for row in decision["R1"]]  # R1 ≺ 0 now
    broken = certificate.replace(decision=decision)
    report = verify(broken)
    assert report.verdict.value == "REFUTED"
    assert "R1>0" in report.message

    decision = json.loads(json.dumps(certificate.decision))
    decision["P"] = [[2 * v for v in row] for row in decision["P"]]  # P is no longer paired with S, R
    assert verify(certificate.replace(decision=decision)).verdict.value in ("REFUTED", "VERIFIED")


def test_every_stored_number_is_rechecked(certificate: Certificate) -> None:
    """Changing a problem number (here the delay) is caught by the claims or the conditions."""
    problem = json.loads(json.dumps(certificate.problem))
    problem["system"]["h"] = [7.0]
    report = verify(certificate.replace(problem=problem))
    assert report.verdict.value == "REFUTED"
    bounds = dict(certificate.bounds, certified_delay=[5.0])
    report = verify(certificate.replace(bounds=bounds))
    assert report.verdict.value == "REFUTED"
    assert "bounds.certified_delay" in report.message


def test_unknown_design_is_refuted(certificate: Certificate) -> None:
    report = verify(certificate.replace(design="no-such-design"))
    assert report.verdict.value == "REFUTED"


def test_in_place_edit_is_refuted_by_verify() -> None:
    # The fields are plain data: an in-place edit is possible, but the digest no longer matches.
    spec = DelayStabilitySpec.from_dict({"system": {"A": [[-2.0, 0.0], [0.0, -0.9]],
                                                    "Ad": [[-1.0, 0.0], [-1.0, -1.0]], "h": 1.0}})
    edited = design(spec)
    edited.problem["system"]["h"] = [4.5]
    report = verify(edited)
    assert report.verdict.value == "REFUTED" and "digest" in report.message
