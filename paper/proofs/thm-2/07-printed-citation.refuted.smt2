; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 07-printed-citation.refuted.smt2
; proof: thm-2 (claims: thm-2, thm-2-proof, eq-4.12, sec-4.2.1)
; step 07-printed-citation: the sentence before Eq. 4.12 as printed: '||P_bar_{s0}||_1 <= 1 - eps_T/2 from Eq. 4.9' (Eq. 4.9 gives >=; a row closer than eps_T has more overlap)
; lemmas: overlap_identity
; expected answer: sat: the step is false as printed; (get-model) prints a counterexample
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const e_s Real) ; ||P_{s0} - P_hat_{s0}||_1
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const o Real) ; ||P_bar_{s0}||_1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (= (* 2.0 o) (- 2.0 e_s)) (>= o 0.0) (>= e_s 0.0))) ; [lemma: overlap_identity] rows have mass 1
(assert (and (>= e_s 0.0) (<= e_s eps_T))) ; [premise: Eq. 4.2]
(define-fun goal () Bool (<= o (- 1.0 (/ eps_T 2.0))))
(assert (not goal))
(check-sat)
(get-model)
