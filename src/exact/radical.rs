//! Exact numbers of the form ±√r·π^(h/2), with r rational and h an integer.
//!
//! Every bracket of the paper is one such number. Products and quotients
//! stay in the form; a sum does only when both terms share √r up to a
//! rational factor and the same power of π.

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::rounding::{self, Format};

/// sign·√square·π^(pi_half/2). Canonical: zero has square 0 and pi_half 0,
/// and `square` is in lowest terms, so equal values have equal fields.
#[derive(Clone, Debug)]
pub struct Radical {
    sign: i8,
    square: BigRational,
    pi_half: i32,
}

// `BigRational`'s own `PartialEq` and `Hash` allow unreduced fractions and so
// divide; the passes compare and hash constants constantly, and a reduced
// fraction is equal exactly when its numerator and denominator are.
impl PartialEq for Radical {
    fn eq(&self, other: &Self) -> bool {
        self.sign == other.sign
            && self.pi_half == other.pi_half
            && self.square.numer() == other.square.numer()
            && self.square.denom() == other.square.denom()
    }
}

impl Eq for Radical {}

impl Hash for Radical {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.sign.hash(state);
        self.pi_half.hash(state);
        self.square.numer().hash(state);
        self.square.denom().hash(state);
    }
}

impl Ord for Radical {
    fn cmp(&self, other: &Self) -> Ordering {
        (self.sign, &self.square, self.pi_half).cmp(&(other.sign, &other.square, other.pi_half))
    }
}

impl PartialOrd for Radical {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Radical {
    pub fn zero() -> Self {
        Radical {
            sign: 0,
            square: BigRational::zero(),
            pi_half: 0,
        }
    }

    pub fn one() -> Self {
        Self::from_rational(BigRational::one())
    }

    pub fn from_integer(n: i64) -> Self {
        Self::from_rational(BigRational::from_integer(n.into()))
    }

    pub fn from_rational(q: BigRational) -> Self {
        let sign = sign_of(&q);
        Self::build(sign, &q * &q, 0)
    }

    /// √q for q ≥ 0.
    pub fn sqrt(q: BigRational) -> Self {
        assert!(!q.is_negative(), "square root of a negative rational");
        let sign = sign_of(&q);
        Self::build(sign, q, 0)
    }

    /// π^(half/2).
    pub fn pi_power(half: i32) -> Self {
        Self::build(1, BigRational::one(), half)
    }

    /// sign·√square·π^(pi_half/2); square must be ≥ 0.
    pub fn new(sign: i8, square: BigRational, pi_half: i32) -> Self {
        assert!(!square.is_negative(), "negative radicand");
        Self::build(sign, square, pi_half)
    }

    /// From a radicand of the caller's: checked to be in lowest terms when
    /// the checks are on, since equality and hashing compare fields (see
    /// `PartialEq`) and `Ratio::new_raw` can make any fraction.
    fn build(sign: i8, square: BigRational, pi_half: i32) -> Self {
        assert!(
            !crate::checks::enabled()
                || square.denom().is_positive() && square.numer().gcd(square.denom()).is_one(),
            "radicand {square} not in lowest terms"
        );
        Self::reduced(sign, square, pi_half)
    }

    /// From a radicand that num-rational's arithmetic made: its results are
    /// in lowest terms.
    fn reduced(sign: i8, square: BigRational, pi_half: i32) -> Self {
        if sign == 0 || square.is_zero() {
            return Self::zero();
        }
        Radical {
            sign: sign.signum(),
            square,
            pi_half,
        }
    }

    pub fn is_zero(&self) -> bool {
        self.sign == 0
    }

    pub fn is_one(&self) -> bool {
        self.sign == 1 && self.pi_half == 0 && self.square.is_one()
    }

    pub fn is_minus_one(&self) -> bool {
        self.sign == -1 && self.pi_half == 0 && self.square.is_one()
    }

    /// -1, 0 or +1.
    pub fn signum(&self) -> i8 {
        self.sign
    }

    /// The radicand r of |x| = √r·π^(h/2).
    pub fn square(&self) -> &BigRational {
        &self.square
    }

    pub fn pi_half(&self) -> i32 {
        self.pi_half
    }

    pub fn abs(&self) -> Self {
        Self::reduced(self.sign.abs(), self.square.clone(), self.pi_half)
    }

    pub fn neg(&self) -> Self {
        Self::reduced(-self.sign, self.square.clone(), self.pi_half)
    }

    pub fn mul(&self, other: &Radical) -> Self {
        Self::reduced(
            self.sign * other.sign,
            &self.square * &other.square,
            self.pi_half + other.pi_half,
        )
    }

    /// self / other; other must be non-zero.
    pub fn div(&self, other: &Radical) -> Self {
        assert!(!other.is_zero(), "division by an exact zero");
        Self::reduced(
            self.sign * other.sign,
            &self.square / &other.square,
            self.pi_half - other.pi_half,
        )
    }

    /// The rational value when the number is rational.
    pub fn to_rational(&self) -> Option<BigRational> {
        if self.pi_half != 0 {
            return None;
        }
        let root = rational_sqrt(&self.square)?;
        Some(if self.sign < 0 { -root } else { root })
    }

    /// The exact sum, when it is again a single radical.
    pub fn checked_add(&self, other: &Radical) -> Option<Radical> {
        if self.is_zero() {
            return Some(other.clone());
        }
        if other.is_zero() {
            return Some(self.clone());
        }
        if self.pi_half != other.pi_half {
            return None;
        }
        // other = self.sign'·√(self.square)·ratio, with ratio rational.
        let ratio = rational_sqrt(&(&other.square / &self.square))?;
        let mut factor = BigRational::from_integer(self.sign.into());
        let signed_ratio = if other.sign < 0 { -ratio } else { ratio };
        factor += signed_ratio;
        let sign = sign_of(&factor);
        Some(Self::reduced(
            sign,
            &self.square * &factor * &factor,
            self.pi_half,
        ))
    }

    /// The nearest f64 (ties to even), rounded once from the exact value.
    pub fn to_f64(&self) -> f64 {
        self.round(Format::F64)
    }

    /// The nearest f32 (ties to even), rounded once from the exact value.
    pub fn to_f32(&self) -> f32 {
        // The f64 carries a value that is exactly an f32.
        self.round(Format::F32) as f32
    }

    fn round(&self, format: Format) -> f64 {
        let magnitude = match self.to_rational() {
            Some(q) => rounding::round_rational(&q.abs(), format),
            None => rounding::round_sqrt_pi_power(&self.square, self.pi_half, format),
        };
        if self.sign < 0 { -magnitude } else { magnitude }
    }
}

fn sign_of(q: &BigRational) -> i8 {
    if q.is_zero() {
        0
    } else if q.is_negative() {
        -1
    } else {
        1
    }
}

/// √q when it is rational.
pub fn rational_sqrt(q: &BigRational) -> Option<BigRational> {
    let n = integer_sqrt(q.numer())?;
    let d = integer_sqrt(q.denom())?;
    Some(BigRational::new(n, d))
}

fn integer_sqrt(n: &BigInt) -> Option<BigInt> {
    if n.is_negative() {
        return None;
    }
    let root = n.sqrt();
    (&root * &root == *n).then_some(root)
}

impl fmt::Display for Radical {
    /// `0`, `1/4`, `sqrt(3/16)`, `-sqrt(5/7)/sqrt(pi)`, `1/(2*sqrt(pi))`, `2*pi/3`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_zero() {
            return write!(f, "0");
        }
        if self.sign < 0 {
            write!(f, "-")?;
        }
        let h = self.pi_half;
        let pi = match h.abs() {
            0 => String::new(),
            1 => "sqrt(pi)".to_string(),
            2 => "pi".to_string(),
            a if a % 2 == 0 => format!("pi^{}", a / 2),
            a => format!("pi^({a}/2)"),
        };
        let Some(q) = rational_sqrt(&self.square) else {
            let root = format!("sqrt({})", self.square);
            return match h.signum() {
                0 => write!(f, "{root}"),
                1 => write!(f, "{root}*{pi}"),
                _ => write!(f, "{root}/{pi}"),
            };
        };
        let (p, d) = (q.numer(), q.denom());
        match (h.signum(), p.is_one(), d.is_one()) {
            (0, _, _) => write!(f, "{q}"),
            (1, true, true) => write!(f, "{pi}"),
            (1, true, false) => write!(f, "{pi}/{d}"),
            (1, false, true) => write!(f, "{p}*{pi}"),
            (1, false, false) => write!(f, "{p}*{pi}/{d}"),
            (_, _, true) => write!(f, "{p}/{pi}"),
            (_, _, false) => write!(f, "{p}/({d}*{pi})"),
        }
    }
}
