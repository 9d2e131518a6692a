//! What `srths surrogate` fits, taken from the campaign itself: the inputs, their
//! distributions and units, the QoIs and the surrogate settings recorded in the campaign.json
//! beside the results file. A results file without one (or with the settings of srths before
//! studies) is read as the paper's campaign, the built-in study.

use super::{CAMPAIGN_JSON, CampaignSettings};
use crate::study::SurrogateStudy;
use anyhow::{Context, Result, anyhow, bail};
use srths_uq::{Inputs, Marginal, QoiSpec};
use std::path::Path;

/// Inputs, QoIs and settings of a campaign's surrogates.
pub struct SurrogateSetup {
    /// The uncertain inputs (columns, distributions, units, labels).
    pub inputs: Inputs,
    /// The QoIs to fit.
    pub qois: Vec<QoiSpec>,
    /// Seed of the split, the Kriging optimiser and the surrogate samples.
    pub seed: u64,
    /// Fraction of the successful runs used for training.
    pub train_fraction: f64,
    /// Published total indices to print beside the surrogate's.
    pub reference: Option<(String, Vec<(String, f64)>)>,
    /// The figures' caption: the study, the record and its intensity.
    pub caption: String,
}

fn from_settings(
    settings: &CampaignSettings,
    surrogate: &SurrogateStudy,
) -> Result<SurrogateSetup> {
    let marginals = settings
        .inputs
        .iter()
        .map(|i| {
            Ok(Marginal {
                label: i.label.clone(),
                ..Marginal::new(&i.column, i.distribution, &i.unit).map_err(|e| anyhow!(e))?
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let mut qois = Vec::new();
    for column in &surrogate.qois {
        let q = settings
            .qois
            .iter()
            .find(|q| &q.spec.column == column)
            .with_context(|| {
                format!("the surrogate QoI {column:?} is not a QoI of the campaign")
            })?;
        qois.push(QoiSpec {
            column: q.spec.column.clone(),
            unit: q.unit.clone(),
            label: q.spec.label.clone(),
        });
    }
    if qois.is_empty() {
        bail!("the campaign names no QoI to fit ([surrogate] qois)");
    }
    Ok(SurrogateSetup {
        inputs: Inputs::new(marginals).map_err(|e| anyhow!(e))?,
        qois,
        seed: surrogate.seed,
        train_fraction: surrogate.train_fraction,
        reference: surrogate
            .reference
            .as_ref()
            .map(|r| (r.label.clone(), r.total.clone())),
        caption: format!(
            "{}; {} x {}; {} runs",
            settings.title,
            settings.record["name"].as_str().unwrap_or("record"),
            settings.excitation.intensity,
            settings.samples
        ),
    })
}

/// The built-in paper study, resolved against the in-process models (no FMU files needed).
fn paper() -> Result<SurrogateSetup> {
    let session = crate::Session::paper(Path::new("."), crate::BackendKind::Rust)?;
    let design = Vec::new();
    let settings = CampaignSettings::new(
        &session.system,
        &session.record,
        session.backend.as_ref(),
        &design,
    )?;
    from_settings(&settings, &session.system.study.surrogate)
}

/// Reads the setup of the campaign whose results file is `results`.
pub fn setup(results: &Path) -> Result<SurrogateSetup> {
    let json = results
        .parent()
        .unwrap_or(Path::new("."))
        .join(CAMPAIGN_JSON);
    let text = match std::fs::read_to_string(&json) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            eprintln!(
                "srths: no {} beside {}: reading it as the paper's campaign (studies/paper.toml)",
                CAMPAIGN_JSON,
                results.display()
            );
            return paper();
        }
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", json.display())),
    };
    let v: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{} is not valid JSON", json.display()))?;
    // Campaigns of srths before studies recorded untyped settings without the QoIs.
    if v["settings"].get("qois").is_none() {
        eprintln!(
            "srths: {} predates study files: reading it as the paper's campaign (studies/paper.toml)",
            json.display()
        );
        return paper();
    }
    let settings: CampaignSettings = serde_json::from_value(v["settings"].clone())
        .with_context(|| format!("{}: unreadable campaign settings", json.display()))?;
    let surrogate: SurrogateStudy = serde_json::from_value(v["surrogate"].clone())
        .with_context(|| format!("{}: unreadable surrogate settings", json.display()))?;
    from_settings(&settings, &surrogate)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_results_file_alone_reads_as_the_paper_campaign() {
        let dir = tempfile::tempdir().unwrap();
        let s = setup(&dir.path().join("results.csv")).unwrap();
        assert_eq!(s.inputs.names(), ["L_b", "L_c", "M", "Z", "K_xa", "K_wa"]);
        assert_eq!(s.inputs.marginals[2].unit, "kg");
        assert_eq!(s.inputs.marginals[1].label, "column length");
        let q: Vec<&str> = s.qois.iter().map(|q| q.column.as_str()).collect();
        assert_eq!(q, ["qoi_mean_abs_x1", "qoi_mean_abs_f"]);
        assert_eq!(
            (s.qois[0].unit.as_str(), s.qois[1].unit.as_str()),
            ("m", "N")
        );
        assert_eq!((s.seed, s.train_fraction), (2024, 0.8));
    }
}
