//! Validation errors: which field broke which rule.

/// A component field outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value} is invalid: {rule}")]
pub struct FieldError {
    /// The field, named as in docs/MODEL.md and the scene format (`k_d`, `c_1`).
    pub field: &'static str,
    /// The offending value, formatted.
    pub value: String,
    /// The rule it breaks.
    pub rule: &'static str,
}

impl FieldError {
    pub(crate) fn new(
        field: &'static str,
        value: impl std::fmt::Display,
        rule: &'static str,
    ) -> Self {
        Self {
            field,
            value: value.to_string(),
            rule,
        }
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &'static str, value: f32) -> Result<f32, FieldError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FieldError::new(field, value, "must be a finite number"))
    }
}

/// Checks that every component of `value` is finite.
pub(crate) fn finite3(field: &'static str, value: glam::Vec3) -> Result<glam::Vec3, FieldError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FieldError::new(field, value, "must be finite"))
    }
}

/// Checks that an RGB intensity or colour is finite and non-negative.
pub(crate) fn non_negative3(
    field: &'static str,
    value: glam::Vec3,
) -> Result<glam::Vec3, FieldError> {
    if value.is_finite() && value.min_element() >= 0.0 {
        Ok(value)
    } else {
        Err(FieldError::new(
            field,
            value,
            "must be finite and non-negative",
        ))
    }
}

/// Checks that a direction is finite and not zero, and normalizes it.
pub(crate) fn direction(field: &'static str, value: glam::Vec3) -> Result<glam::Vec3, FieldError> {
    value
        .try_normalize()
        .ok_or_else(|| FieldError::new(field, value, "must be a finite, non-zero direction"))
}
