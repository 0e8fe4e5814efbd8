//! Fixes the modelDescription's `generationDateAndTime` when this crate is built, from the
//! sources rather than the clock (reproducible builds): `SOURCE_DATE_EPOCH` (the
//! reproducible-builds.org convention) if set, else the date of the last git commit, else
//! a fixed date (a source tarball without git).

use std::process::Command;

/// For sources that are neither in git nor given a `SOURCE_DATE_EPOCH`.
const FALLBACK: &str = "2021-01-01T00:00:00Z";

fn main() {
    println!("cargo:rerun-if-env-changed=SOURCE_DATE_EPOCH");
    let date = match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(text) => match text.trim().parse::<i64>() {
            Ok(epoch) => utc_date_time(epoch),
            Err(_) => panic!("SOURCE_DATE_EPOCH = {text:?} is not a number of seconds"),
        },
        Err(_) => last_commit_date().unwrap_or_else(|| FALLBACK.to_owned()),
    };
    println!("cargo:rustc-env=FMU_EXPORT_GENERATION_DATE={date}");
}

/// The last commit's date as seconds since the epoch, converted here (git's own
/// formatting depends on its version and the time zone); rebuilt when HEAD moves.
fn last_commit_date() -> Option<String> {
    let git = |args: &[&str]| -> Option<String> {
        let out = Command::new("git").args(args).output().ok()?;
        out.status
            .success()
            .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
    };
    let epoch: i64 = git(&["log", "-1", "--format=%ct"])?.parse().ok()?;
    for path in ["HEAD", "logs/HEAD"] {
        if let Some(p) = git(&["rev-parse", "--path-format=absolute", "--git-path", path]) {
            println!("cargo:rerun-if-changed={p}");
        }
    }
    Some(utc_date_time(epoch))
}

/// `YYYY-MM-DDThh:mm:ssZ` (xs:dateTime in UTC) of a Unix time.
fn utc_date_time(epoch: i64) -> String {
    let (days, secs) = (epoch.div_euclid(86_400), epoch.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (H. Hinnant's `civil_from_days`).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        secs / 3600,
        secs % 3600 / 60,
        secs % 60
    )
}
