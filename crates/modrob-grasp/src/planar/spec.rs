//! Object specifications of the command line: `disk:R`, `ellipse:A,B`,
//! `bspline:FILE.toml` (see [`crate::planar::bspline::BSplineFile`]).

use super::{BSpline, Disk, Ellipse, PlanarCurve, PlanarError};
use nalgebra::Vector2;

/// One of the built-in planar objects.
#[derive(Debug, Clone, PartialEq)]
pub enum Object {
    /// A disk about the origin.
    Disk(Disk),
    /// An ellipse about the origin.
    Ellipse(Ellipse),
    /// A uniform cubic B-spline.
    BSpline(BSpline),
}

impl Object {
    /// Parses `disk:R`, `ellipse:A,B` or `bspline:FILE.toml` (the file is read).
    pub fn parse(spec: &str) -> Result<Self, PlanarError> {
        let bad = |reason: String| PlanarError::InvalidSpec {
            spec: spec.to_string(),
            reason,
        };
        let (kind, rest) = spec
            .split_once(':')
            .ok_or_else(|| bad("expected disk:R, ellipse:A,B or bspline:FILE.toml".into()))?;
        let numbers = |s: &str| -> Result<Vec<f64>, PlanarError> {
            s.split(',')
                .map(|x| {
                    x.trim()
                        .parse::<f64>()
                        .map_err(|e| bad(format!("`{x}` is not a number: {e}")))
                })
                .collect()
        };
        match kind.trim() {
            "disk" => match numbers(rest)?.as_slice() {
                [r] => Ok(Object::Disk(Disk::new(*r)?)),
                v => Err(bad(format!(
                    "disk takes one radius, got {} numbers",
                    v.len()
                ))),
            },
            "ellipse" => match numbers(rest)?.as_slice() {
                [a, b] => Ok(Object::Ellipse(Ellipse::new(*a, *b)?)),
                v => Err(bad(format!(
                    "ellipse takes two semi-axes A,B, got {} numbers",
                    v.len()
                ))),
            },
            "bspline" => {
                let text = read_capped(rest).map_err(bad)?;
                BSpline::from_toml(&text)
                    .map(Object::BSpline)
                    .map_err(|e| match e {
                        PlanarError::InvalidSpec { reason, .. } => bad(reason),
                        other => bad(other.to_string()),
                    })
            }
            other => Err(bad(format!(
                "unknown object kind `{other}` (disk, ellipse or bspline)"
            ))),
        }
    }

    /// The most bytes a `bspline:FILE` object file may have (64 MiB, the cap of every
    /// input file of the command line).
    pub const MAX_FILE_BYTES: u64 = 64 << 20;

    fn inner(&self) -> &dyn PlanarCurve {
        match self {
            Object::Disk(c) => c,
            Object::Ellipse(c) => c,
            Object::BSpline(c) => c,
        }
    }
}

/// Reads the text file `path`, at most [`Object::MAX_FILE_BYTES`] (so that
/// `/dev/zero` or a disk image cannot fill the memory); the error says what failed.
fn read_capped(path: &str) -> Result<String, String> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(Object::MAX_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| format!("cannot read `{path}`: {e}"))?;
    if bytes.len() as u64 > Object::MAX_FILE_BYTES {
        return Err(format!(
            "`{path}` is larger than the input limit of {} MiB",
            Object::MAX_FILE_BYTES >> 20
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "`{path}` is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

impl PlanarCurve for Object {
    fn domain(&self) -> (f64, f64) {
        self.inner().domain()
    }
    fn is_closed(&self) -> bool {
        self.inner().is_closed()
    }
    fn point(&self, u: f64) -> Vector2<f64> {
        self.inner().point(u)
    }
    fn derivative(&self, u: f64) -> Vector2<f64> {
        self.inner().derivative(u)
    }
    fn second_derivative(&self, u: f64) -> Vector2<f64> {
        self.inner().second_derivative(u)
    }
    fn size(&self) -> f64 {
        self.inner().size()
    }
    fn centre(&self) -> Vector2<f64> {
        self.inner().centre()
    }
    fn orientation(&self) -> f64 {
        self.inner().orientation()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_specs_and_names_bad_ones() {
        assert_eq!(
            Object::parse("disk:2").unwrap(),
            Object::Disk(Disk::new(2.0).unwrap())
        );
        assert!(matches!(
            Object::parse("ellipse:4,2.5").unwrap(),
            Object::Ellipse(_)
        ));
        for bad in [
            "disk",
            "disk:-1",
            "disk:x",
            "ellipse:1",
            "cube:1",
            "bspline:/nonexistent.toml",
        ] {
            let e = Object::parse(bad).unwrap_err();
            assert!(!e.to_string().is_empty(), "{bad}");
        }
        let e = Object::parse("ellipse:1").unwrap_err().to_string();
        assert!(e.contains("ellipse:1"), "{e}");
    }

    #[test]
    fn reads_bspline_files() {
        let dir = std::env::temp_dir().join(format!("modrob-spec-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("sq.toml");
        std::fs::write(
            &path,
            "closed = true\ncontrol_points = [[1,-1],[1,1],[-1,1],[-1,-1]]\n",
        )
        .unwrap();
        let o = Object::parse(&format!("bspline:{}", path.display())).unwrap();
        assert_eq!(o.domain(), (0.0, 4.0));
        std::fs::write(
            &path,
            "closed = true\ncontrol_points = [[1,-1],[1,1],[-1,1]]\n",
        )
        .unwrap();
        let e = Object::parse(&format!("bspline:{}", path.display())).unwrap_err();
        assert!(e.to_string().contains("at least 4"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
