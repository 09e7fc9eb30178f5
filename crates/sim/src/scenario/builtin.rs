//! The built-in plants and laws of [`Registry::builtin`], each parsed by its owner's own type:
//! `xcell50` ([`XCell50Params`]), `chain` ([`ChainParams`]), `quadrotor_altitude`
//! ([`QuadrotorParams`]); `sync`, `no_nn`, `full_information` ([`SyncLawParams`] with the
//! network [`RbfSpec`] under `nn`), `zhang_lewis` ([`ZhangLewisParams`], with `nn`) and
//! `feedback_linearising` ([`FeedbackLinearisingParams`]).

use std::sync::Arc;

use serde_json::{Map, Value};
use synctrack_control::{
    ControlError, FeedbackLinearisingLaw, FeedbackLinearisingParams, LawVariant, SyncLaw,
    SyncLawParams, ZhangLewisLaw, ZhangLewisParams,
};
use synctrack_nn::{NnError, RbfSpec};
use synctrack_plant::{
    ChainParams, Plant, PlantError, QuadrotorParams, UncertaintySpec, XCell50, XCell50Params,
};

use super::registry::{
    CustomLaw, LawBuild, LawContext, LawPrototype, PaperLaw, PlantContext, PlantTeam, Plants,
    Registry, parse_section,
};
use crate::error::InvalidField;

/// A plant error under `prefix` (`plant.params.a0`).
pub(crate) fn plant_error(prefix: &str, e: PlantError) -> InvalidField {
    match e {
        PlantError::InvalidParam { field, reason } => {
            InvalidField::new(format!("{prefix}.{field}"), reason)
        }
        other => InvalidField::new(prefix, other.to_string()),
    }
}

fn control_error(prefix: &str, e: ControlError) -> InvalidField {
    match e {
        ControlError::InvalidParam { field, reason } => {
            InvalidField::new(format!("{prefix}.{field}"), reason)
        }
        ControlError::DimensionMismatch {
            what,
            expected,
            got,
        } => InvalidField::new(
            format!("{prefix}.nn.inputs"),
            format!("the law needs {expected} NN inputs ({what}), the network has {got}"),
        ),
        ControlError::Nn(e) => nn_error(&format!("{prefix}.nn"), e),
        other => InvalidField::new(prefix, other.to_string()),
    }
}

fn nn_error(prefix: &str, e: NnError) -> InvalidField {
    match e {
        NnError::InvalidParam { field, reason } => {
            InvalidField::new(format!("{prefix}.{field}"), reason)
        }
        other => InvalidField::new(prefix, other.to_string()),
    }
}

/// `N` copies of one plant, refusing an `uncertainty` section the model has no use for.
fn copies<P: Plant + 'static>(
    model: &str,
    plant: P,
    ctx: &PlantContext<'_>,
) -> Result<Arc<dyn PlantTeam>, InvalidField> {
    if ctx.uncertainty.is_some() {
        return Err(InvalidField::new(
            "uncertainty",
            format!("the `{model}` plant has no parameter perturbation model (only `xcell50` has)"),
        ));
    }
    Ok(Arc::new(Plants::same(plant, ctx.followers)))
}

fn xcell50(v: &Value, ctx: &PlantContext<'_>) -> Result<Arc<dyn PlantTeam>, InvalidField> {
    let params: XCell50Params = parse_section(v, "plant.params")?;
    let nominal = params
        .validate()
        .map_err(|e| plant_error("plant.params", e))?;
    Ok(match ctx.uncertainty {
        None => Arc::new(Plants::same(nominal, ctx.followers)),
        Some(u) => Arc::new(Plants::each(perturbed(&nominal, u, ctx.followers)?)),
    })
}

/// One perturbed airframe per follower. `u` comes from the [`PlantContext`], its seed already
/// resolved (the section's own, else the scenario seed).
fn perturbed(
    nominal: &XCell50,
    u: &UncertaintySpec,
    followers: usize,
) -> Result<Vec<XCell50>, InvalidField> {
    u.validate().map_err(|e| plant_error("uncertainty", e))?;
    (1..=followers)
        .map(|id| {
            nominal
                .perturbed(u, id)
                .map_err(|e| plant_error("uncertainty", e))
        })
        .collect()
}

fn chain(v: &Value, ctx: &PlantContext<'_>) -> Result<Arc<dyn PlantTeam>, InvalidField> {
    let params: ChainParams = parse_section(v, "plant.params")?;
    let plant = params
        .validate()
        .map_err(|e| plant_error("plant.params", e))?;
    copies("chain", plant, ctx)
}

fn quadrotor(v: &Value, ctx: &PlantContext<'_>) -> Result<Arc<dyn PlantTeam>, InvalidField> {
    let params: QuadrotorParams = parse_section(v, "plant.params")?;
    let plant = params
        .validate()
        .map_err(|e| plant_error("plant.params", e))?;
    copies("quadrotor_altitude", plant, ctx)
}

/// The `controller` object of the paper's law (less `law`) with the plant's control
/// direction filled in when the file leaves it out.
fn sync_params(
    m: &Map<String, Value>,
    variant: LawVariant,
    ctx: &LawContext,
    warnings: &mut Vec<String>,
) -> Result<(SyncLawParams, Value), InvalidField> {
    let mut m = m.clone();
    if m.contains_key("variant") {
        return Err(InvalidField::new(
            "controller.variant",
            "choose the law with `controller.law` (sync, no_nn, full_information)",
        ));
    }
    let nn = m
        .remove("nn")
        .ok_or_else(|| InvalidField::new("controller.nn", "missing: the RBF network"))?;
    match m.get("control_direction") {
        None | Some(Value::Null) => {
            m.insert("control_direction".into(), ctx.control_direction.into());
        }
        Some(v) => {
            if v.as_f64() != Some(ctx.control_direction) {
                warnings.push(format!(
                    "controller.control_direction: {v} differs from the plant's sign of g ({})",
                    ctx.control_direction
                ));
            }
        }
    }
    let mut p: SyncLawParams = parse_section(&Value::Object(m), "controller")?;
    p.variant = variant;
    Ok((p, nn))
}

fn sync_law(variant: LawVariant) -> Arc<LawBuild> {
    Arc::new(
        move |m: &Map<String, Value>, ctx: &LawContext, warnings: &mut Vec<String>| {
            let (params, nn) = sync_params(m, variant, ctx, warnings)?;
            let law = params
                .validate()
                .map_err(|e| control_error("controller", e))?;
            same_relative_degree(law.relative_degree(), ctx)?;
            let spec: RbfSpec = parse_section(&nn, "controller.nn")?;
            let nn = Arc::new(spec.validate().map_err(|e| nn_error("controller.nn", e))?);
            let law = SyncLaw::new(&law, nn, ctx.internal_dim)
                .map_err(|e| control_error("controller", e))?;
            Ok(Arc::new(PaperLaw(law)) as Arc<dyn LawPrototype>)
        },
    )
}

/// `controller.lambda` must give the plants' relative degree.
fn same_relative_degree(rho: usize, ctx: &LawContext) -> Result<(), InvalidField> {
    if rho != ctx.relative_degree {
        return Err(InvalidField::new(
            "controller.lambda",
            format!(
                "gives relative degree {rho}, the plant has {}",
                ctx.relative_degree
            ),
        ));
    }
    Ok(())
}

/// The `zhang_lewis` law: [`ZhangLewisParams`] from the `controller` object less `nn`, the
/// network from `nn`; `g_nominal` must have the plants' sign of g.
fn zhang_lewis_law() -> Arc<LawBuild> {
    Arc::new(
        |m: &Map<String, Value>, ctx: &LawContext, _warnings: &mut Vec<String>| {
            let mut m = m.clone();
            let nn = m
                .remove("nn")
                .ok_or_else(|| InvalidField::new("controller.nn", "missing: the RBF network"))?;
            let params: ZhangLewisParams = parse_section(&Value::Object(m), "controller")?;
            let law = params
                .validate()
                .map_err(|e| control_error("controller", e))?;
            same_relative_degree(law.relative_degree(), ctx)?;
            if law.control_direction() != ctx.control_direction {
                return Err(InvalidField::new(
                    "controller.g_nominal",
                    format!(
                        "{} has the wrong sign: the plant's g has sign {} (with the wrong sign \
                         the loop is unstable)",
                        params.g_nominal, ctx.control_direction
                    ),
                ));
            }
            let spec: RbfSpec = parse_section(&nn, "controller.nn")?;
            let nn = Arc::new(spec.validate().map_err(|e| nn_error("controller.nn", e))?);
            let law = ZhangLewisLaw::new(&law, nn, ctx.internal_dim)
                .map_err(|e| control_error("controller", e))?;
            Ok(Arc::new(CustomLaw(law)) as Arc<dyn LawPrototype>)
        },
    )
}

/// The `feedback_linearising` law: [`FeedbackLinearisingParams`] from the `controller` object.
fn feedback_linearising_law() -> Arc<LawBuild> {
    Arc::new(
        |m: &Map<String, Value>, ctx: &LawContext, _warnings: &mut Vec<String>| {
            let params: FeedbackLinearisingParams =
                parse_section(&Value::Object(m.clone()), "controller")?;
            let law = params
                .validate()
                .map_err(|e| control_error("controller", e))?;
            same_relative_degree(law.relative_degree(), ctx)?;
            Ok(Arc::new(CustomLaw(FeedbackLinearisingLaw::new(&law))) as Arc<dyn LawPrototype>)
        },
    )
}

/// The schema of the paper law's `controller` object: [`SyncLawParams`] with `nn`
/// ([`RbfSpec`]) and without `variant` (the law's name chooses it).
fn sync_schema() -> Value {
    with_nn(
        serde_json::to_value(schemars::schema_for!(SyncLawParams)).unwrap_or(Value::Null),
        &["variant"],
        &["control_direction"],
    )
}

/// A law's `controller` schema `s` with the network `nn` ([`RbfSpec`], required) added, the
/// properties `drop` removed and the properties `optional` no longer required.
fn with_nn(mut s: Value, drop: &[&str], optional: &[&str]) -> Value {
    let nn = serde_json::to_value(schemars::schema_for!(RbfSpec)).unwrap_or(Value::Null);
    let mut nn_defs = Map::new();
    let nn = match nn {
        Value::Object(mut o) => {
            if let Some(Value::Object(d)) = o.remove("$defs") {
                nn_defs = d;
            }
            o.remove("$schema");
            Value::Object(o)
        }
        other => other,
    };
    if let Some(o) = s.as_object_mut() {
        if let Some(p) = o.get_mut("properties").and_then(Value::as_object_mut) {
            for d in drop {
                p.remove(*d);
            }
            p.insert("nn".into(), nn);
        }
        if let Some(Value::Array(req)) = o.get_mut("required") {
            req.retain(|r| !optional.iter().any(|o| r == *o));
            req.push("nn".into());
        }
        let defs = o
            .entry("$defs")
            .or_insert_with(|| Value::Object(Map::new()));
        if let Some(d) = defs.as_object_mut() {
            d.extend(nn_defs);
        }
    }
    s
}

fn schema<T: schemars::JsonSchema>() -> Value {
    serde_json::to_value(schemars::schema_for!(T)).unwrap_or(Value::Null)
}

/// Put the built-in plants and laws into `r`.
pub(crate) fn register(r: &mut Registry) {
    r.plant_raw(
        "xcell50",
        "The X-Cell 50 helicopter in vertical flight (the paper's (27)); `params` default to the paper's constants; supports `uncertainty`.",
        schema::<XCell50Params>,
        Arc::new(xcell50),
    );
    r.plant_raw(
        "chain",
        "A chain of integrators y^(ρ) = b0 + Σ drift_j x_j + g0 (u + d), no internal dynamics.",
        schema::<ChainParams>,
        Arc::new(chain),
    );
    r.plant_raw(
        "quadrotor_altitude",
        "The altitude channel of a quadrotor (z, w, ω), put into normal form by automatic differentiation; relative degree 3.",
        schema::<QuadrotorParams>,
        Arc::new(quadrotor),
    );
    let laws = [
        (
            "sync",
            LawVariant::Synchronised,
            "The paper's synchronized adaptive NN law (13)-(14) on the neighbours' weighted averages.",
        ),
        (
            "no_nn",
            LawVariant::NoNn,
            "The paper's law without the NN term (baseline).",
        ),
        (
            "full_information",
            LawVariant::FullInformation,
            "The paper's law with every follower tracking the leader directly (baseline).",
        ),
    ];
    for (name, variant, description) in laws {
        r.law_raw(name, description, sync_schema, sync_law(variant));
    }
    for alias in ["synchronised", "synchronized", "paper"] {
        // `sync` was registered just above.
        let _ = r.law_alias(alias, "sync");
    }
    r.law_raw(
        "zhang_lewis",
        "Zhang and Lewis (Automatica 2012): cooperative adaptive NN tracking on the sliding-mode error of the local neighbourhood error, NN of the agent's own state, no neighbour's highest derivative; input scaled by 1/g_nominal (docs/comparison.md).",
        || with_nn(schema::<ZhangLewisParams>(), &[], &[]),
        zhang_lewis_law(),
    );
    r.law_raw(
        "feedback_linearising",
        "Consensus tracking with the model known: u = (y_r^(rho) - sum lambda_j zbar_(j+1) - k s - b(x)) / g(x), the only law given the plant's b and g (docs/comparison.md).",
        schema::<FeedbackLinearisingParams>,
        feedback_linearising_law(),
    );
}
