//! What the subcommands share: loading the detector and the robot model, a progress bar,
//! writing to standard output, and the flag parser of every choice ([`choice`]).
//!
//! Not for domain code (that lives in the libraries) and not for one subcommand's own helpers.

use std::ffi::OsStr;
use std::marker::PhantomData;
use std::path::Path;

use anyhow::Result;
use clap::builder::{PossibleValue, TypedValueParser};
use clap::error::ErrorKind;
use clap::ValueEnum;

use ajar_detector::{Detector, Device};
use ajar_robot::StretchModel;

/// The detector named by `--model`, or the shipped one; with a name for reports.
pub(crate) fn load_detector(path: Option<&Path>) -> Result<(Detector, Device, String)> {
    match path {
        Some(p) => {
            let (d, device) = ajar_detector::from_file(p)?;
            Ok((d, device, p.display().to_string()))
        }
        None => {
            let (d, device) = ajar_detector::shipped()?;
            Ok((
                d,
                device,
                "shipped models/ajar-detector.safetensors".to_string(),
            ))
        }
    }
}

/// The built-in robot model, or the URDF at `urdf`.
pub(crate) fn load_robot_model(urdf: Option<&Path>) -> Result<StretchModel> {
    Ok(match urdf {
        Some(path) => StretchModel::from_urdf_file(path)?,
        None => StretchModel::builtin(),
    })
}

/// A progress bar over `n` items named `items` (`episodes`, `views`), with a message slot.
pub(crate) fn progress_bar(n: usize, items: &str) -> Result<indicatif::ProgressBar> {
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {items}{{msg}} (eta {{eta}})"
    ))?
    .progress_chars("=> ");
    Ok(indicatif::ProgressBar::new(n as u64).with_style(style))
}

/// Writes a command's output; a closed pipe (`ajar ... | head`) is not an error.
pub(crate) fn write_stdout(text: &str) -> Result<()> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

/// The parser of a flag whose value is one of `T`'s choices (`#[arg(value_parser =
/// choice::<T>("planner"))]`): the names are `T`'s, and a wrong one is refused naming the flag
/// and what it chooses, e.g. `--planner: unknown planner "rrt"; use ajar or baseline`.
pub(crate) fn choice<T>(what: &'static str) -> Choice<T> {
    Choice {
        what,
        note: None,
        chosen: PhantomData,
    }
}

/// See [`choice`].
#[derive(Clone)]
pub(crate) struct Choice<T> {
    /// What the flag chooses (`planner`, `floor`).
    what: &'static str,
    /// Said after the names, in brackets.
    note: Option<&'static str>,
    chosen: PhantomData<fn() -> T>,
}

impl<T> Choice<T> {
    /// Adds a note to the refusal, after the names.
    pub(crate) fn note(self, note: &'static str) -> Self {
        Self {
            note: Some(note),
            ..self
        }
    }
}

/// `a`, `a or b`, `a, b or c`.
fn one_of(names: &[&str]) -> String {
    match names {
        [] => String::new(),
        [one] => one.to_string(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}

impl<T: ValueEnum + Clone + Send + Sync + 'static> TypedValueParser for Choice<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<T, clap::Error> {
        let text = value.to_string_lossy();
        T::from_str(&text, false).map_err(|_| {
            let values: Vec<PossibleValue> = T::value_variants()
                .iter()
                .filter_map(ValueEnum::to_possible_value)
                .collect();
            let names: Vec<&str> = values.iter().map(PossibleValue::get_name).collect();
            let flag = arg
                .and_then(clap::Arg::get_long)
                .map_or_else(|| self.what.to_string(), |long| format!("--{long}"));
            let note = self.note.map_or_else(String::new, |n| format!(" ({n})"));
            let message = format!(
                "{flag}: unknown {} {text:?}; use {}{note}\n",
                self.what,
                one_of(&names)
            );
            clap::Error::raw(ErrorKind::InvalidValue, message).with_cmd(cmd)
        })
    }

    /// The names, for `--help` (without the variants' Rust documentation).
    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(
            T::value_variants()
                .iter()
                .filter_map(ValueEnum::to_possible_value)
                .map(|value| value.help(None::<&'static str>)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_listed_as_a_sentence() {
        assert_eq!(one_of(&["ros2"]), "ros2");
        assert_eq!(one_of(&["ajar", "baseline"]), "ajar or baseline");
        assert_eq!(
            one_of(&["auto", "drawer", "left", "right"]),
            "auto, drawer, left or right"
        );
    }
}

/// The simulated driver's goal semantics (`--driver`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum DriverChoice {
    /// Goals end when every joint has arrived.
    Ideal,
    /// As stretch_driver ends them.
    Stretch,
}

impl From<DriverChoice> for ajar_sim::DriverBehaviour {
    fn from(choice: DriverChoice) -> Self {
        match choice {
            DriverChoice::Ideal => ajar_sim::DriverBehaviour::Ideal,
            DriverChoice::Stretch => ajar_sim::DriverBehaviour::StretchDriver,
        }
    }
}

/// The longest duration a flag takes (s): a day. Longer is a typo, and past about 1.8e19 s a
/// `Duration` cannot hold it at all.
const MAX_SECONDS: f64 = 86_400.0;

/// The parser of a duration flag in seconds (`#[arg(value_parser = seconds)]`): a finite number
/// above zero and at most a day.
pub(crate) fn seconds(text: &str) -> std::result::Result<f64, String> {
    let s: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a number of seconds"))?;
    if !s.is_finite() || s <= 0.0 || s > MAX_SECONDS {
        return Err(format!(
            "{text} s is not a duration ajar takes (above 0, at most {MAX_SECONDS} s)"
        ));
    }
    Ok(s)
}

/// The highest ROS domain id: DDS computes its ports from the id, and above 232 they pass
/// 65535 (the ROS 2 documentation on ROS_DOMAIN_ID).
const MAX_ROS_DOMAIN: u16 = 232;

/// The parser of a `--domain` flag: a ROS domain id, 0 to 232.
pub(crate) fn ros_domain(text: &str) -> std::result::Result<u16, String> {
    let d: u16 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a ROS domain id (0 to {MAX_ROS_DOMAIN})"))?;
    if d > MAX_ROS_DOMAIN {
        return Err(format!(
            "{d} is not a ROS domain id: DDS has no ports for ids above {MAX_ROS_DOMAIN}"
        ));
    }
    Ok(d)
}
