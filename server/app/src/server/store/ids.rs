//! Share ids and owner tokens. Ids are 12 base-62 characters from the OS
//! random source (71 bits: unguessable and short); tokens are 32 random
//! bytes, stored only as their SHA-256.

use sha2::{Digest, Sha256};

const ALPHABET: &[u8; 62] = b"0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
/// Length of a share id.
pub const ID_LEN: usize = 12;

fn random_bytes<const N: usize>() -> anyhow::Result<[u8; N]> {
    let mut b = [0u8; N];
    getrandom::fill(&mut b).map_err(|e| anyhow::anyhow!("OS random source: {e}"))?;
    Ok(b)
}

/// A new share id (uniform over base 62 by rejection sampling).
pub fn new_id() -> anyhow::Result<String> {
    let mut out = String::with_capacity(ID_LEN);
    while out.len() < ID_LEN {
        for b in random_bytes::<32>()? {
            // 248 = 4 * 62: keep bytes below it so every character is equally likely.
            if b < 248 && out.len() < ID_LEN {
                out.push(char::from(ALPHABET[usize::from(b % 62)]));
            }
        }
    }
    Ok(out)
}

/// A new owner token (64 hex characters, 256 bits).
pub fn new_token() -> anyhow::Result<String> {
    Ok(hex(&random_bytes::<32>()?))
}

/// SHA-256 of a token, hex.
pub fn hash_token(token: &str) -> String {
    hex(&Sha256::digest(token.as_bytes()))
}

/// True when `id` has the shape of a share id (checked before any query).
pub fn valid_id(id: &str) -> bool {
    id.len() == ID_LEN && id.bytes().all(|b| b.is_ascii_alphanumeric())
}

fn hex(b: &[u8]) -> String {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(b.len() * 2);
    for x in b {
        let _ = write!(s, "{x:02x}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_have_the_shape_and_differ() {
        let a = new_id().unwrap();
        let b = new_id().unwrap();
        assert!(valid_id(&a) && valid_id(&b));
        assert_ne!(a, b);
        assert_eq!(new_token().unwrap().len(), 64);
        assert_eq!(hash_token("x"), hash_token("x"));
    }
}
